#include "gui/crowd_editor_app.h"
#include "base/clock.h"
#include "base/stats.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/scene_json.h"
#include "crowd/time_track.h"
#include "gui/app_window.h"
#include "gui/crowd_bodies.h"
#include "gui/crowd_editor.h"
#include "gui/gl_3d.h"
#include "gui/gl_canvas.h"
#include "gui/ui_script.h"
#include "motion/data_folder.h"

namespace troupe::gui {

namespace {

constexpr float kPanelWidth = 300;
constexpr float kStatusHeight = 26;

using Clock = std::chrono::steady_clock;

// What the window's callbacks need.
struct Window {
  CrowdEditor* editor = nullptr;
  bool show_help = false;
};

std::string chord(int key, int mods) {
  std::string name;
  switch (key) {
    case GLFW_KEY_DELETE:
      name = "delete";
      break;
    case GLFW_KEY_BACKSPACE:
      name = "delete";
      break;
    case GLFW_KEY_ESCAPE:
      name = "escape";
      break;
    case GLFW_KEY_SPACE:
      name = "space";
      break;
    case GLFW_KEY_F1:
      name = "f1";
      break;
    default:
      if (const char* n = glfwGetKeyName(key, 0))
        name = n;
      else if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
        name = std::string(1, static_cast<char>('a' + (key - GLFW_KEY_A)));
  }
  if (name.empty()) return "";
  std::string c;
  if (mods & GLFW_MOD_CONTROL) c += "ctrl+";
  if (mods & GLFW_MOD_SHIFT) c += "shift+";
  if (mods & GLFW_MOD_ALT) c += "alt+";
  return c + name;
}

void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  auto* win = static_cast<Window*>(glfwGetWindowUserPointer(w));
  if (action == GLFW_RELEASE || ImGui::GetIO().WantCaptureKeyboard) return;
  const std::string c = chord(key, mods);
  if (c == "f1")
    win->show_help = !win->show_help;
  else if (!c.empty())
    win->editor->key(c);
}

void on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
  auto* win = static_cast<Window*>(glfwGetWindowUserPointer(w));
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  if (action == GLFW_PRESS) {
    if (ImGui::GetIO().WantCaptureMouse) return;
    win->editor->mouse_down({x, y}, button, mods);
  } else {
    win->editor->mouse_up({x, y}, button);  // always, so a gesture ends even over a panel
  }
}

void on_cursor(GLFWwindow* w, double x, double y) {
  auto* win = static_cast<Window*>(glfwGetWindowUserPointer(w));
  win->editor->mouse_move({x, y});
}

void on_scroll(GLFWwindow* w, double, double dy) {
  auto* win = static_cast<Window*>(glfwGetWindowUserPointer(w));
  if (ImGui::GetIO().WantCaptureMouse) return;
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  win->editor->scroll({x, y}, dy);
}

// ---- drawing the top view ----

void draw_scene(GlCanvas& canvas, const CrowdEditor& ed, double& upload_ms) {
  const crowd::Scene& s = ed.scene();
  for (const auto& o : s.obstacles) canvas.line_strip(o.polygon, rgba(90, 90, 90), true);
  canvas.flush();
  upload_ms = canvas.draw_paths(s, ed.revision());
  if (ed.show_interactions)
    canvas.draw_layer(0, ed.revision(), [&s](GlCanvas& c) {
      for (const auto& it : s.spatial)
        c.segment(s.characters[static_cast<std::size_t>(it.a)].path[static_cast<std::size_t>(it.i)],
                  s.characters[static_cast<std::size_t>(it.b)].path[static_cast<std::size_t>(it.j)],
                  rgba(30, 30, 30, 110));
    });
  for (std::size_t c = 0; c < s.cages.size(); ++c) {
    const auto& cage = s.cages[c];
    if (cage.domain != crowd::CageDomain::space) continue;
    const bool selected = static_cast<int>(c) == ed.selected_cage(), second = static_cast<int>(c) == ed.second_cage();
    const std::uint32_t colour = selected ? rgba(150, 60, 200) : second ? rgba(60, 140, 220) : rgba(120, 90, 160, 200);
    canvas.thick_strip(cage.boundary, colour, selected || second ? 2.5 : 1.5, true);
    for (std::size_t k = 0; k < cage.boundary.size(); ++k) {
      const bool hovered = ed.hovered_cage() == static_cast<int>(c) && ed.hovered_vertex() == static_cast<int>(k);
      canvas.point(cage.boundary[k], hovered ? rgba(255, 200, 0) : colour, hovered ? 11.f : 7.f);
    }
  }
  if (!ed.stroke().empty() && ed.stroke_domain() == crowd::CageDomain::space)
    canvas.thick_strip(ed.stroke(), ed.tool() == Tool::cut ? rgba(230, 60, 60) : rgba(40, 40, 40), 2);
  for (const auto& [c, p] : ed.characters_now()) canvas.point(p, character_colour(c, 255), 6.f);
  for (const Vec2& p : ed.collision_points()) canvas.point(p, rgba(230, 20, 20, 220), 8.f);
  // Pins on top: a red ring.
  for (const Vec2& p : ed.pinned_points()) canvas.point(p, rgba(220, 30, 30), 14.f);
  for (const Vec2& p : ed.pinned_points()) canvas.point(p, rgba(255, 255, 255), 6.f);
  canvas.flush();
}

// The time-track panel: each character's track as a line at its row from
// its first to its last reference time, the time cages, and each
// character's reference time at the current scene time.
void draw_time_tracks(GlCanvas& canvas, const CrowdEditor& ed) {
  const crowd::Scene& s = ed.scene();
  const std::vector<int>& rows = ed.track_rows();
  canvas.draw_layer(1, ed.revision(), [&](GlCanvas& g) {
    for (std::size_t c = 0; c < s.characters.size(); ++c) {
      const auto& ch = s.characters[c];
      if (ch.time.empty()) continue;
      const double row = rows[c];
      g.segment({ch.time.front(), row}, {ch.time.back(), row}, character_colour(static_cast<int>(c), 150));
    }
  });
  for (std::size_t c = 0; c < s.characters.size(); ++c) {  // who is in the scene now, on its time track
    crowd::PathPlace at;
    if (!crowd::place_at_time(s.characters[c], ed.time(), at)) continue;
    canvas.point({ed.time(), static_cast<double>(rows[c])}, character_colour(static_cast<int>(c), 255), 4.f);
  }
  for (std::size_t c = 0; c < s.cages.size(); ++c) {
    const auto& cage = s.cages[c];
    if (cage.domain != crowd::CageDomain::time) continue;
    const bool selected = static_cast<int>(c) == ed.selected_cage();
    const std::uint32_t colour = selected ? rgba(20, 130, 110) : rgba(60, 150, 130, 200);
    canvas.thick_strip(cage.boundary, colour, selected ? 2.5 : 1.5, true);
    for (std::size_t k = 0; k < cage.boundary.size(); ++k) {
      const bool hovered = ed.hovered_cage() == static_cast<int>(c) && ed.hovered_vertex() == static_cast<int>(k);
      canvas.point(cage.boundary[k], hovered ? rgba(255, 200, 0) : colour, hovered ? 11.f : 7.f);
    }
  }
  if (ed.dragged_track() >= 0) {  // the track being moved, and where it would go
    const auto& ch = s.characters[static_cast<std::size_t>(ed.dragged_track())];
    const double row = ed.dragged_track_row();
    canvas.thick_segment({ch.time.front(), row}, {ch.time.back(), row}, rgba(40, 40, 40, 200), 3);
  }
  if (!ed.stroke().empty() && ed.stroke_domain() == crowd::CageDomain::time)
    canvas.thick_strip(ed.stroke(), ed.tool() == Tool::cut ? rgba(230, 60, 60) : rgba(40, 40, 40), 2);
  canvas.flush();
}

// The 3D view: the ground grid and every character alive now as a stick
// figure in its colour (a dot on the ground while its body is being made).
void draw_3d(Gl3d& gl, const CrowdEditor& ed, CrowdBodies* bodies, const View2D& view, double ratio, double window_h) {
  const auto px = [&](double v) { return static_cast<int>(std::lround(v * ratio)); };
  gl.begin(ed.camera, px(view.origin.x), px(window_h - view.origin.y - view.size.y), px(view.size.x), px(view.size.y));
  const OrbitCamera& cam = ed.camera;
  gl.grid({cam.target.x, 0, cam.target.z}, 0.8 * cam.distance + 500, 100, rgba(215, 215, 215), rgba(180, 180, 180));
  std::vector<motion::Vec3> joints;
  std::vector<int> parents;
  for (const auto& [c, p] : ed.characters_now()) {
    const std::uint32_t colour = character_colour(c, 255);
    if (bodies && bodies->joints_at(ed.scene(), c, ed.time(), joints, parents)) {
      for (std::size_t j = 0; j < joints.size(); ++j)
        if (parents[j] >= 0) gl.bone(joints[static_cast<std::size_t>(parents[j])], joints[j], 5, colour);
    } else {
      gl.point({100 * p.x, 2, 100 * p.y}, 25, colour);
    }
  }
  gl.flush();
}

// ---- panels ----

struct PanelState {
  float margin = 0.5f;
  int max_vertices = 30;
  float radius = 0.5f;
  char save_as[512] = {};
  char script_path[512] = {};
  char bvh_dir[512] = {};
  char gltf[512] = {};
};

void side_panel(CrowdEditor& ed, PanelState& ps, Window& win, float height) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, height - kStatusHeight));
  ImGui::Begin("troupe edit", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const crowd::Scene& s = ed.scene();
  ImGui::TextWrapped("%s%s", ed.scene_path().c_str(), ed.modified() ? " (modified)" : "");
  ImGui::Text("%zu characters, %lld path points", s.characters.size(), s.path_points());
  ImGui::Text("%zu interactions, %zu cages", s.spatial.size(), s.cages.size());
  ImGui::Separator();
  ImGui::Text("Tool");
  int tool = static_cast<int>(ed.tool());
  const char* names[] = {"Select / drag (S)", "Lasso (L)", "Cut (C)", "Pin (P)"};
  for (int t = 0; t < 4; ++t)
    if (ImGui::RadioButton(names[t], tool == t)) ed.set_tool(static_cast<Tool>(t));
  ImGui::SliderFloat("margin (m)", &ps.margin, 0.1f, 3.0f, "%.2f");
  ImGui::SliderInt("max vertices", &ps.max_vertices, 4, 80);
  ImGui::Separator();
  if (ImGui::Button("Undo")) ed.undo();
  ImGui::SameLine();
  if (ImGui::Button("Redo")) ed.redo();
  ImGui::SameLine();
  if (ImGui::Button("Fit view")) ed.fit_view();
  if (ImGui::Button("Merge (M)")) ed.merge_selected_cages();
  ImGui::SameLine();
  if (ImGui::Button("Convert (T)")) ed.convert_selected_cage();
  ImGui::SameLine();
  if (ImGui::Button("Delete")) ed.delete_selected_cage();
  if (ImGui::Button("Unpin (U)")) ed.unpin_selected_cage();
  if (ImGui::Button("Copy")) ed.copy_selected_cage();
  ImGui::SameLine();
  if (ImGui::Button("Paste")) ed.paste_at_mouse(false);
  ImGui::SameLine();
  if (ImGui::Button("Duplicate")) ed.paste_at_mouse(true);
  ImGui::SameLine();
  if (ImGui::Button("Stitch (J)")) ed.stitch_selected_cages();
  if (ImGui::Button("Rotate +15")) ed.rotate_selected_cage(15);
  ImGui::SameLine();
  if (ImGui::Button("-15")) ed.rotate_selected_cage(-15);
  ImGui::SameLine();
  if (ImGui::Button("-1 s")) ed.shift_selected_cage_in_time(-1);
  ImGui::SameLine();
  if (ImGui::Button("+1 s")) ed.shift_selected_cage_in_time(1);
  ImGui::Separator();
  ImGui::SliderFloat("radius (m)", &ps.radius, 0.1f, 1.5f, "%.2f");
  if (ImGui::Button("Resolve collisions (R)")) ed.resolve_collisions();
  ImGui::SameLine();
  if (ImGui::Button("Show (K)")) ed.check_collisions();
  ImGui::Separator();
  ImGui::Checkbox("interactions (I)", &ed.show_interactions);
  ImGui::Checkbox("3D view (3)", &ed.show_3d);
  ImGui::SameLine();
  ImGui::Checkbox("time tracks", &ed.show_time_tracks);
  static const char* sorts[] = {"index", "id", "x", "y", "timing", "end"};
  static const crowd::TrackSort sort_by[] = {crowd::TrackSort::index, crowd::TrackSort::id,     crowd::TrackSort::x,
                                             crowd::TrackSort::y,     crowd::TrackSort::timing, crowd::TrackSort::end};
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::BeginCombo("sort", "by...")) {
    for (int k = 0; k < 6; ++k)
      if (ImGui::Selectable(sorts[k])) ed.sort_tracks(sort_by[k]);
    ImGui::EndCombo();
  }
  ImGui::Separator();
  ImGui::Text("Playback");
  if (ImGui::Button(ed.playing ? "Pause" : "Play")) ed.playing = !ed.playing;
  ImGui::SameLine();
  float speed = static_cast<float>(ed.speed);
  ImGui::SetNextItemWidth(120);
  if (ImGui::SliderFloat("speed", &speed, 0.1f, 8.0f, "%.1fx")) ed.speed = speed;
  float t = static_cast<float>(ed.time());
  if (ImGui::SliderFloat("time (s)", &t, static_cast<float>(ed.start_time()),
                         static_cast<float>(ed.start_time() + ed.duration()), "%.1f"))
    ed.set_time(t);
  ImGui::Separator();
  if (ImGui::Button("Save (Ctrl+S)")) ed.save();
  ImGui::InputText("##saveas", ps.save_as, sizeof ps.save_as);
  ImGui::SameLine();
  if (ImGui::Button("Save as") && ps.save_as[0]) ed.save_as(ps.save_as);
  ImGui::InputText("##script", ps.script_path, sizeof ps.script_path);
  ImGui::SameLine();
  if (ImGui::Button("Save edit script") && ps.script_path[0]) ed.save_edit_script(ps.script_path);
  ImGui::Separator();
  ImGui::Text("Export (full body)");
  ImGui::InputTextWithHint("##bvh", "BVH folder", ps.bvh_dir, sizeof ps.bvh_dir);
  ImGui::InputTextWithHint("##gltf", "crowd.glb or .gltf", ps.gltf, sizeof ps.gltf);
  if (ImGui::Button("Export")) ed.start_export(ps.bvh_dir, ps.gltf);
  ImGui::Separator();
  if (ImGui::Button("Shortcuts (F1)")) win.show_help = !win.show_help;
  ImGui::End();
}

void status_bar(const CrowdEditor& ed, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(0, height - kStatusHeight));
  ImGui::SetNextWindowSize(ImVec2(width, kStatusHeight));
  ImGui::Begin("status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  const crowd::OpReport& r = ed.last_update();
  if (ed.message_is_error())
    ImGui::TextColored(ImVec4(1, 0.35f, 0.35f, 1), "%s", ed.message().c_str());
  else
    ImGui::Text("[%s] %s", tool_name(ed.tool()), ed.message().c_str());
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, width - 560));
  ImGui::Text("last update: solve %.2f ms, path %.2f ms | %d interactions, residual %.2f cm", r.solve_ms, r.multiply_ms,
              r.interactions, 100 * r.interaction_residual_m);
  ImGui::End();
}

void help_window(Window& win) {
  if (!win.show_help) return;
  ImGui::SetNextWindowPos(ImVec2(kPanelWidth + 40, 40), ImGuiCond_Once);
  ImGui::SetNextWindowSize(ImVec2(620, 420), ImGuiCond_Once);
  ImGui::Begin("Shortcuts", &win.show_help);
  for (const Shortcut& s : shortcuts()) {
    ImGui::TextColored(ImVec4(0.9f, 0.8f, 0.3f, 1), "%s", s.keys);
    ImGui::SameLine(190);
    ImGui::TextWrapped("%s", s.what);
  }
  ImGui::End();
}

}  // namespace

int run_crowd_editor(const EditorAppOptions& o) {
  crowd::Scene scene = crowd::load_scene(o.scene_path);
  std::vector<UiEvent> events;
  if (!o.script.empty()) events = load_ui_script(o.script);
  const bool headless = !o.script.empty() || o.frames > 0;

  // An autosave newer than the scene: recover it, ignore it, or ask.
  const std::string autosave = autosave_path_for(o.scene_path);
  bool offer_recovery = false;
  std::error_code ec;
  if (std::filesystem::exists(autosave, ec) &&
      std::filesystem::last_write_time(autosave, ec) >= std::filesystem::last_write_time(o.scene_path, ec)) {
    if (o.recover == EditorAppOptions::Recover::yes) {
      scene = crowd::load_scene(autosave);
      std::fprintf(stderr, "recovered the autosave %s\n", autosave.c_str());
    } else if (o.recover == EditorAppOptions::Recover::ask) {
      if (headless)
        std::fprintf(stderr, "note: an autosave newer than the scene exists (%s); --recover loads it\n",
                     autosave.c_str());
      else
        offer_recovery = true;
    }
  }

  EditorOptions eo;
  eo.margin = o.margin;
  eo.max_vertices = o.max_vertices;
  eo.collision_radius = o.collision_radius;
  eo.autosave_interval_s = o.autosave_s;
  eo.autosave_path = autosave;
  try {
    eo.data_dir = motion::locate_data_folder(o.data).path;
  } catch (const base::Error& e) {
    if (!o.data.empty()) throw;  // a folder named on the command line must exist
    std::fprintf(stderr, "note: no data folder, so no full-body export: %s\n", e.what());
  }
  auto editor = std::make_unique<CrowdEditor>(std::move(scene), o.scene_path, eo, o.session);

  Window win;
  win.editor = editor.get();
  AppWindowOptions wo;
  wo.title = "troupe edit — " + o.scene_path;
  wo.width = o.width, wo.height = o.height;
  wo.vsync = !headless;
  AppWindow window(wo, {&win, on_key, on_mouse_button, on_cursor, on_scroll});
  GlCanvas canvas;
  if (!canvas.init()) throw base::Error("edit: " + canvas.error());
  Gl3d gl3d;
  if (!gl3d.init()) throw base::Error("edit: " + gl3d.error());
  std::unique_ptr<CrowdBodies> bodies;
  if (!eo.data_dir.empty()) bodies = std::make_unique<CrowdBodies>(eo.data_dir);

  UiScriptPlayer player(std::move(events));
  PanelState panel;
  panel.margin = static_cast<float>(o.margin);
  panel.max_vertices = o.max_vertices;
  panel.radius = static_cast<float>(o.collision_radius);
  const auto start = Clock::now();
  auto last = start;
  std::vector<double> frame_ms, upload_ms;
  int frame = 0;
  bool script_done = player.done();
  bool fitted = false;
  while (!window.should_close()) {
    const auto frame_start = Clock::now();
    window.begin_frame();
    const int w = window.width, h = window.height;
    // The canvas: right of the panel, above the status bar.
    View2D& view = editor->view();
    const double cw = std::max(1.0, w - static_cast<double>(kPanelWidth)),
                 ch = std::max(1.0, h - static_cast<double>(kStatusHeight));
    const double time_h = editor->show_time_tracks ? std::max(120.0, std::round(0.3 * ch)) : 0;
    view.origin = {kPanelWidth, 0};
    view.size = {cw, std::max(1.0, ch - time_h)};
    View2D& tview = editor->time_view();
    tview.origin = {kPanelWidth, ch - time_h};
    tview.size = {cw, std::max(1.0, time_h)};
    if (!fitted) editor->fit_view(), fitted = true;

    std::string shot;
    if (!script_done) script_done = !player.step(*editor, shot);
    const double dt = base::seconds_since(last);
    last = Clock::now();
    editor->advance(dt);
    editor->tick(base::seconds_since(start));
    editor->poll_export();

    side_panel(*editor, panel, win, static_cast<float>(h));
    status_bar(*editor, static_cast<float>(w), static_cast<float>(h));
    help_window(win);
    if (offer_recovery) {
      ImGui::OpenPopup("Recover autosave?");
      offer_recovery = false;
    }
    if (ImGui::BeginPopupModal("Recover autosave?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::Text("%s is newer than the scene. Recover it?", autosave.c_str());
      if (ImGui::Button("Recover")) {
        editor = std::make_unique<CrowdEditor>(crowd::load_scene(autosave), o.scene_path, eo, o.session);
        win.editor = editor.get();
        fitted = false;
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Discard")) ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }

    window.clear(0.97f, 0.97f, 0.96f);
    double up = 0;
    if (editor->show_3d) {
      // Bodies follow the scene a few characters a frame, not during a drag.
      if (bodies && !editor->dragging()) bodies->update(editor->scene(), editor->revision(), editor->time(), 8);
      draw_3d(gl3d, *editor, bodies.get(), view, window.pixel_ratio(), h);
    } else {
      canvas.begin(view, window.pixel_ratio(), h);
      draw_scene(canvas, *editor, up);
    }
    if (editor->show_time_tracks) {
      canvas.begin(tview, window.pixel_ratio(), h);
      draw_time_tracks(canvas, *editor);
    }
    window.end_frame(o.bench);

    ++frame;
    const bool last_frame = headless && script_done && frame >= std::max(o.frames, 1);
    window.present(shot, last_frame, o.screenshot);
    frame_ms.push_back(base::ms_since(frame_start));
    if (up > 0) upload_ms.push_back(up);
    if (last_frame) break;
  }

  if (!o.out.empty()) crowd::save_scene(editor->scene(), o.out);
  if (!o.edit_script.empty()) editor->save_edit_script(o.edit_script);
  if (editor->message_is_error()) std::fprintf(stderr, "last message: %s\n", editor->message().c_str());
  if (o.bench) {
    std::printf("frames: %zu, frame time median %.2f ms, 95%% %.2f ms (window %dx%d, renderer: %s)\n", frame_ms.size(),
                base::median(frame_ms), base::percentile(frame_ms, 0.95), o.width, o.height, window.renderer().c_str());
    std::printf("path uploads: %zu, median %.2f ms\n", upload_ms.size(), base::median(upload_ms));
    std::printf(
        "edit update per mouse move while dragging: %zu moves, median %.3f ms, 95%% %.3f ms "
        "(solve median %.3f ms, path update median %.3f ms)\n",
        editor->move_ms().size(), base::median(editor->move_ms()), base::percentile(editor->move_ms(), 0.95),
        base::median(editor->solve_ms()), base::median(editor->multiply_ms()));
  }
  return 0;
}

}  // namespace troupe::gui
