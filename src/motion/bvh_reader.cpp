// BVH reader: a hand-written tokenizer over the whole file in memory, with
// std::from_chars for numbers. Hierarchy parsing is iterative (no recursion
// depth to exhaust on hostile input); frame lines are parsed value by value
// and must hold exactly the channel count.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "base/math.h"
#include "base/text.h"
#include "motion/bvh.h"

namespace troupe::motion {

namespace {

constexpr double kDegToRad = base::kRadPerDeg;
constexpr int kMaxJoints = 100000;
// A skeleton without channels reads no frame lines, so nothing in the file
// backs its Frames: count: at most this many rest joint poses (frames × joints).
constexpr unsigned long long kMaxRestPoses = 1000000;
// Joint poses reserved up front; a longer clip grows its vectors as it is read.
constexpr unsigned long long kMaxReservedPoses = 1ULL << 20;

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
// Whitespace inside a line: is_space without the line ends.
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

class Parser {
 public:
  Parser(std::string_view text, const std::string& name)
      : p_(text.data()), end_(text.data() + text.size()), name_(name) {}

  Clip parse() {
    if (p_ == end_) fail("empty file: expected 'HIERARCHY'");
    expect_keyword("HIERARCHY");
    expect_keyword("ROOT");
    parse_hierarchy();
    parse_motion();
    return std::move(clip_);
  }

 private:
  // Joint names are copied into messages raw; escape what binary junk left in them.
  [[noreturn]] void fail(const std::string& what) const {
    throw base::ParseError(name_, line_, base::escape_control(what));
  }

  void skip_space() {
    while (p_ < end_ && is_space(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }

  // The next whitespace-separated token, or "" at the end of the file (then
  // line_ points back at the last line that had content, so "got end of
  // file" errors name a real line).
  std::string_view next_token() {
    skip_space();
    if (p_ == end_) {
      line_ = last_token_line_;
      return {};
    }
    const char* start = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    last_token_line_ = line_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

  void expect_keyword(std::string_view keyword, std::string_view context = {}) {
    const auto t = next_token();
    if (t != keyword)
      fail("expected '" + std::string(keyword) + "'" + (context.empty() ? "" : " " + std::string(context)) + ", got " +
           base::quote_token(t));
  }

  // The rest of the line, trimmed: joint names may contain spaces. A '{' at
  // the end of the line ("JOINT Hips {") is taken as the opening brace.
  std::string rest_of_line_name(std::string_view what) {
    brace_on_name_line_ = false;
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n' && *p_ != '\r') ++p_;
    const char* stop = p_;
    while (stop > start && (stop[-1] == ' ' || stop[-1] == '\t')) --stop;
    if (stop > start && stop[-1] == '{') {
      brace_on_name_line_ = true;
      --stop;
      while (stop > start && (stop[-1] == ' ' || stop[-1] == '\t')) --stop;
    }
    std::string name(start, static_cast<std::size_t>(stop - start));
    last_token_line_ = line_;
    if (name.empty()) fail("expected a " + std::string(what) + " name");
    if (name == "{") fail("expected a " + std::string(what) + " name before '{'");
    // Names reach JSON summaries, glTF and database metadata: printable UTF-8 only.
    if (!printable_utf8(name))
      fail("expected a " + std::string(what) + " name of printable UTF-8 characters, got " + base::quote_token(name));
    return name;
  }

  static bool printable_utf8(std::string_view s) {
    for (std::size_t i = 0; i < s.size();) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c < 0x80) {
        if (c < 0x20 || c == 0x7f) return false;
        ++i;
        continue;
      }
      const int n = c >= 0xf0 ? (c <= 0xf4 ? 3 : -1) : c >= 0xe0 ? 2 : c >= 0xc2 ? 1 : -1;
      if (n < 0 || s.size() - i <= static_cast<std::size_t>(n)) return false;
      std::uint32_t cp = c & (n == 1 ? 0x1f : n == 2 ? 0x0f : 0x07);
      for (int k = 1; k <= n; ++k) {
        const auto d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
        if ((d & 0xc0) != 0x80) return false;
        cp = (cp << 6) | (d & 0x3f);
      }
      if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff))
        return false;
      i += static_cast<std::size_t>(n) + 1;
    }
    return true;
  }

  void open_brace(const std::string& context) {
    if (!brace_on_name_line_) expect_keyword("{", context);
  }

  double number(std::string_view what) {
    const auto t = next_token();
    double v;
    if (!base::parse_finite_double(t, v))
      fail("expected a number for " + std::string(what) + ", got " + base::quote_token(t));
    if (std::abs(v) > kMaxBvhValue)
      fail(std::string(what) + " " + std::string(t) + " is beyond ±1e7 (the file's length unit)");
    return v;
  }

  Vec3 offset() {
    expect_keyword("OFFSET");
    Vec3 v;
    v.x = number("OFFSET x");
    v.y = number("OFFSET y");
    v.z = number("OFFSET z");
    return v;
  }

  std::vector<Channel> channels(const std::string& joint) {
    expect_keyword("CHANNELS", "after OFFSET of joint '" + joint + "'");
    const auto t = next_token();
    int n = -1;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), n);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || n < 0 || n > 6)
      fail("expected a channel count from 0 to 6 for joint '" + joint + "', got " + base::quote_token(t));
    std::vector<Channel> out;
    unsigned seen = 0;
    for (int i = 0; i < n; ++i) {
      const auto c = next_token();
      const auto ch = parse_channel(c);
      if (!ch)
        fail("expected " + std::to_string(n) + " channel names for joint '" + joint + "' (" + std::to_string(i) +
             " read), got " + base::quote_token(c));
      const unsigned bit = 1u << static_cast<unsigned>(*ch);
      if (seen & bit) fail("channel " + std::string(c) + " appears twice on joint '" + joint + "'");
      seen |= bit;
      out.push_back(*ch);
    }
    return out;
  }

  void parse_hierarchy() {
    Skeleton& sk = clip_.skeleton;
    std::vector<int> stack;  // open joints
    {
      Joint root;
      root.name = rest_of_line_name("ROOT");
      open_brace("after ROOT " + root.name);
      root.offset = offset();
      root.channels = channels(root.name);
      sk.add_joint(std::move(root));
      stack.push_back(0);
    }
    while (!stack.empty()) {
      const auto t = next_token();
      if (t == "JOINT") {
        if (sk.joint_count() >= kMaxJoints) fail("more than 100000 joints");
        if (stack.size() >= static_cast<std::size_t>(kMaxBvhDepth))
          fail("joints nested more than " + std::to_string(kMaxBvhDepth) +
               " deep (a real skeleton has fewer than 20 levels)");
        Joint j;
        j.name = rest_of_line_name("JOINT");
        j.parent = stack.back();
        open_brace("after JOINT " + j.name);
        j.offset = offset();
        j.channels = channels(j.name);
        stack.push_back(sk.joint_count());
        sk.add_joint(std::move(j));
      } else if (t == "End") {
        expect_keyword("Site", "after 'End'");
        expect_keyword("{", "after End Site");
        EndSite e;
        e.parent = stack.back();
        e.offset = offset();
        expect_keyword("}", "closing End Site");
        sk.add_end_site(e);
      } else if (t == "}") {
        stack.pop_back();
      } else if (t == "ROOT") {
        fail("expected 'JOINT', 'End Site' or '}', got a second 'ROOT' (one hierarchy per file is supported)");
      } else {
        fail("expected 'JOINT', 'End Site' or '}' inside joint '" + sk.joint(stack.back()).name + "', got " +
             base::quote_token(t));
      }
    }
  }

  // The value after a header label such as "Frames:", which may be glued to
  // it ("Frames:12").
  std::string_view header_value(std::string_view label, std::string_view context) {
    const auto t = next_token();
    if (t == label) return next_token();
    if (t.size() > label.size() && t.substr(0, label.size()) == label) return t.substr(label.size());
    fail("expected '" + std::string(label) + "' " + std::string(context) + ", got " + base::quote_token(t));
  }

  // Per-channel plan for turning a frame line into a pose.
  struct Slot {
    int joint;
    Channel channel;
  };

  void parse_motion() {
    const auto t = next_token();
    if (t == "ROOT") fail("expected 'MOTION', got a second 'ROOT' (one hierarchy per file is supported)");
    if (t == "}") fail("expected 'MOTION', got an extra '}'");
    if (t != "MOTION") fail("expected 'MOTION' after the hierarchy, got " + base::quote_token(t));

    long long frames = -1;
    {
      const auto num = header_value("Frames:", "after MOTION");
      const auto r = std::from_chars(num.data(), num.data() + num.size(), frames);
      if (r.ec != std::errc() || r.ptr != num.data() + num.size() || frames < 0)
        fail("expected a non-negative whole number of frames after 'Frames:', got " + base::quote_token(num));
      const auto joints = static_cast<unsigned long long>(clip_.skeleton.joint_count());
      if (clip_.skeleton.channel_count() == 0 && static_cast<unsigned long long>(frames) > kMaxRestPoses / joints)
        fail("Frames: " + std::to_string(frames) + " is not plausible for a skeleton without channels (at most " +
             std::to_string(kMaxRestPoses / joints) + " frames of " + std::to_string(joints) + " joints)");
    }
    expect_keyword("Frame", "(as in 'Frame Time:')");
    {
      const auto num = header_value("Time:", "after 'Frame'");
      double dt;
      if (!base::parse_finite_double(num, dt) || dt <= 0)
        fail("expected a positive frame time in seconds after 'Frame Time:', got " + base::quote_token(num));
      if (dt < kMinBvhFrameTime || dt > kMaxBvhFrameTime)
        fail("expected a frame time from 1e-06 to 60 seconds after 'Frame Time:', got " + base::quote_token(num));
      clip_.frame_time = dt;
    }

    const Skeleton& sk = clip_.skeleton;
    const int J = sk.joint_count();
    std::vector<Slot> slots;
    for (int j = 0; j < J; ++j)
      for (Channel c : sk.joint(j).channels) slots.push_back({j, c});
    const std::size_t C = slots.size();

    // Move to the start of the first frame line.
    while (p_ < end_ && (is_blank(*p_) || *p_ == '\r')) ++p_;
    if (p_ < end_ && *p_ == '\n') {
      ++p_;
      ++line_;
    } else if (p_ < end_) {
      fail("expected the end of the line after the frame time, got " + base::quote_token(next_token()));
    }

    // Never trust Frames: for allocation: every value takes at least two
    // bytes (a digit and a separator).
    const auto remaining = static_cast<unsigned long long>(end_ - p_);
    // (A skeleton without channels was bounded on the Frames: line.) Nor
    // reserve more than kMaxReservedPoses joint poses: many joints without
    // channels make a pose far bigger than its frame line.
    const auto uframes = static_cast<unsigned long long>(frames);
    const unsigned long long plausible = C == 0 ? uframes : remaining / (2 * C) + 1;
    const unsigned long long by_size = std::max(1ULL, kMaxReservedPoses / static_cast<unsigned long long>(J));
    const auto reserve = static_cast<std::size_t>(std::min({uframes, plausible, by_size}));
    clip_.rotations.reserve(reserve * static_cast<std::size_t>(J));
    clip_.translations.reserve(reserve * static_cast<std::size_t>(J));

    std::vector<double> values(C);
    slots_ = &slots;
    std::vector<Quat> rot(static_cast<std::size_t>(J));
    std::vector<Vec3> trans(static_cast<std::size_t>(J));
    long long read = 0;
    while (read < frames) {
      if (C == 0) {
        clip_.append(rest_pose_ref(rot, trans));
        ++read;
        continue;
      }
      skip_blank_lines();
      if (p_ >= end_) {
        line_ = last_token_line_;
        fail("file ends after " + std::to_string(read) + " frames, but 'Frames:' says " + std::to_string(frames) +
             " (truncated file?)");
      }
      read_frame_line(values, read);
      to_pose(slots, values, rot, trans);
      clip_.append({rot, trans});
      ++read;
    }
    skip_blank_lines();
    if (p_ < end_)
      fail("expected the end of the file after " + std::to_string(frames) +
           " frames ('Frames: " + std::to_string(frames) + "'), got more data: " + base::quote_token(next_token()));
  }

  PoseRef rest_pose_ref(std::vector<Quat>& rot, std::vector<Vec3>& trans) {
    const Skeleton& sk = clip_.skeleton;
    for (int j = 0; j < sk.joint_count(); ++j) {
      rot[static_cast<std::size_t>(j)] = Quat::identity();
      trans[static_cast<std::size_t>(j)] = sk.joint(j).offset;
    }
    return {rot, trans};
  }

  // Skips whitespace-only lines.
  void skip_blank_lines() {
    for (;;) {
      const char* q = p_;
      while (q < end_ && (is_blank(*q) || *q == '\r')) ++q;
      if (q < end_ && *q == '\n') {
        p_ = q + 1;
        ++line_;
      } else {
        if (q == end_) p_ = q;
        return;
      }
    }
  }

  void read_frame_line(std::vector<double>& values, long long frame) {
    const std::size_t C = values.size();
    last_token_line_ = line_;
    for (std::size_t i = 0; i < C; ++i) {
      while (p_ < end_ && is_blank(*p_)) ++p_;
      if (p_ >= end_ || *p_ == '\n' || *p_ == '\r')
        fail("expected " + std::to_string(C) + " values on frame line " + std::to_string(frame + 1) + ", got " +
             std::to_string(i));
      const char* start = p_;
      while (p_ < end_ && !is_space(*p_)) ++p_;
      const std::string_view token{start, static_cast<std::size_t>(p_ - start)};
      if (!base::parse_finite_double(token, values[i]))
        fail("expected a number for value " + std::to_string(i + 1) + " of frame " + std::to_string(frame + 1) +
             ", got " + base::quote_token(token));
      if (std::abs(values[i]) > kMaxBvhValue) {
        const Slot& slot = (*slots_)[i];
        const bool position = is_position(slot.channel);
        fail("value " + std::to_string(i + 1) + " of frame " + std::to_string(frame + 1) + " (" +
             (position ? "a translation of joint '" : "a rotation of joint '") + clip_.skeleton.joint(slot.joint).name +
             "') is " + std::string(token) + ", beyond ±1e7 " + (position ? "(the file's length unit)" : "degrees"));
      }
    }
    while (p_ < end_ && (is_blank(*p_) || *p_ == '\r')) ++p_;
    if (p_ < end_ && *p_ != '\n')
      fail("expected " + std::to_string(C) + " values on frame line " + std::to_string(frame + 1) +
           ", got more: " + base::quote_token(next_token()));
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }

  void to_pose(const std::vector<Slot>& slots, const std::vector<double>& values, std::vector<Quat>& rot,
               std::vector<Vec3>& trans) const {
    const Skeleton& sk = clip_.skeleton;
    for (int j = 0; j < sk.joint_count(); ++j) {
      rot[static_cast<std::size_t>(j)] = Quat::identity();
      trans[static_cast<std::size_t>(j)] = sk.joint(j).offset;
    }
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const auto j = static_cast<std::size_t>(slots[i].joint);
      const Channel c = slots[i].channel;
      const int axis = channel_axis(c);
      if (is_position(c)) {
        trans[j][axis] = values[i];
      } else {
        const double h = 0.5 * kDegToRad * values[i];
        const double s = std::sin(h), co = std::cos(h);
        const Quat r = axis == 0 ? Quat{co, s, 0, 0} : axis == 1 ? Quat{co, 0, s, 0} : Quat{co, 0, 0, s};
        rot[j] = rot[j] * r;
      }
    }
  }

  const char* p_;
  const char* end_;
  const std::string& name_;
  long line_ = 1;
  long last_token_line_ = 1;
  bool brace_on_name_line_ = false;
  const std::vector<Slot>* slots_ = nullptr;  // of the frame lines, for messages
  Clip clip_;
};

}  // namespace

Clip parse_bvh(std::string_view text, const std::string& source_name) { return Parser(text, source_name).parse(); }

Clip read_bvh_file(const std::string& path) { return parse_bvh(base::read_file(path), path); }

}  // namespace troupe::motion
