// BVH parse throughput: troupe's reader against Assimp's BVH importer on every
// .bvh file of one folder (by default mocap/bandai2 of the shared data).
//
//   bench_bvh_parse [benchmark flags] [FOLDER]
//
// FOLDER holds the .bvh files; without it the folder is
// $TROUPE_DATA/mocap/bandai2 when TROUPE_DATA is set, else the project's
// default data folder's mocap/bandai2 (TROUPE_BENCH_BVH_DIR, set by CMake).
//
// Four benchmarks, each one iteration over the whole folder, repeated:
//   troupe/parse_bvh          bytes preloaded, parse_bvh only
//   troupe/read_bvh_file      file read + parse
//   assimp/ReadFileFromMemory bytes preloaded
//   assimp/ReadFile           file read + import
// Assimp runs with no post-processing and without its skeleton dummy mesh
// (AI_CONFIG_IMPORT_NO_SKELETON_MESHES), so both sides only build the
// hierarchy and the animation. The files are read once before timing, so the
// file variants run on a warm page cache. Throughput is total file bytes over
// wall time; the summary uses the median over the repetitions.
#include <unistd.h>

#include <assimp/config.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/file_io.h"
#include "motion/bvh.h"

#ifndef TROUPE_BENCH_BVH_DIR
#define TROUPE_BENCH_BVH_DIR "../shared/data/mocap/bandai2"
#endif

namespace {

namespace fs = std::filesystem;

constexpr int kRepetitions = 3;
constexpr double kTargetRatio = 3.0;

struct Corpus {
  std::string folder;
  std::vector<std::string> paths;
  std::vector<std::string> bytes;  // contents of paths[i]
  std::int64_t total_bytes = 0;
};

Corpus& corpus() {
  static Corpus c;
  return c;
}

void finish(benchmark::State& state, std::int64_t frames) {
  state.SetBytesProcessed(state.iterations() * corpus().total_bytes);
  state.counters["files"] = static_cast<double>(corpus().paths.size());
  state.counters["frames"] = static_cast<double>(frames);
}

void troupe_parse_memory(benchmark::State& state) {
  const Corpus& c = corpus();
  std::int64_t frames = 0;
  for (auto _ : state) {
    frames = 0;
    for (std::size_t i = 0; i < c.paths.size(); ++i) {
      const troupe::motion::Clip clip = troupe::motion::parse_bvh(c.bytes[i], c.paths[i]);
      frames += clip.frame_count();
      benchmark::DoNotOptimize(clip.rotations.data());
    }
  }
  finish(state, frames);
}

void troupe_read_file(benchmark::State& state) {
  const Corpus& c = corpus();
  std::int64_t frames = 0;
  for (auto _ : state) {
    frames = 0;
    for (const auto& path : c.paths) {
      const troupe::motion::Clip clip = troupe::motion::read_bvh_file(path);
      frames += clip.frame_count();
      benchmark::DoNotOptimize(clip.rotations.data());
    }
  }
  finish(state, frames);
}

// Assimp 5.2's BVH loader keeps its node list (BVHLoader::mNodes) from one
// ReadFile to the next on the same Importer, so a second BVH read through one
// Importer expects the first file's channels too and fails with "Unexpected
// end of file while trying to read a float". Each file therefore gets a fresh
// Importer; constructing one costs ~5 µs, noise next to the import itself.

void configure(Assimp::Importer& importer) { importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1); }

// Frames of the scene's animation, or −1 when the import failed.
std::int64_t assimp_frames(const aiScene* scene) {
  if (scene == nullptr || scene->mNumAnimations == 0 || scene->mAnimations[0]->mNumChannels == 0) return -1;
  return scene->mAnimations[0]->mChannels[0]->mNumRotationKeys;
}

void assimp_read_memory(benchmark::State& state) {
  const Corpus& c = corpus();
  std::int64_t frames = 0;
  for (auto _ : state) {
    frames = 0;
    for (std::size_t i = 0; i < c.paths.size(); ++i) {
      Assimp::Importer importer;  // one per file, see configure()
      configure(importer);
      const aiScene* scene = importer.ReadFileFromMemory(c.bytes[i].data(), c.bytes[i].size(), 0, "bvh");
      const std::int64_t f = assimp_frames(scene);
      if (f < 0) {
        state.SkipWithError(("Assimp failed on " + c.paths[i] + ": " + importer.GetErrorString()).c_str());
        return;
      }
      frames += f;
      benchmark::DoNotOptimize(scene);
    }
  }
  finish(state, frames);
}

void assimp_read_file(benchmark::State& state) {
  const Corpus& c = corpus();
  std::int64_t frames = 0;
  for (auto _ : state) {
    frames = 0;
    for (const auto& path : c.paths) {
      Assimp::Importer importer;  // one per file, see configure()
      configure(importer);
      const aiScene* scene = importer.ReadFile(path, 0);
      const std::int64_t f = assimp_frames(scene);
      if (f < 0) {
        state.SkipWithError(("Assimp failed on " + path + ": " + importer.GetErrorString()).c_str());
        return;
      }
      frames += f;
      benchmark::DoNotOptimize(scene);
    }
  }
  finish(state, frames);
}

// The console reporter, also keeping each repetition's throughput.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  // Colour only on a terminal, so piped or logged output stays plain text.
  CollectingReporter() : ConsoleReporter(::isatty(STDOUT_FILENO) != 0 ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      Result& res = results_[r.run_name.function_name];
      if (r.error_occurred) {
        res.error = r.error_message;
        continue;
      }
      if (r.real_accumulated_time > 0)
        res.mb_per_s.push_back(static_cast<double>(r.iterations) * static_cast<double>(corpus().total_bytes) /
                               r.real_accumulated_time / 1e6);
      const auto fr = r.counters.find("frames");
      if (fr != r.counters.end()) res.frames = static_cast<std::int64_t>(fr->second.value);
    }
  }

  struct Result {
    std::vector<double> mb_per_s;
    std::int64_t frames = -1;
    std::string error;
    double median() const {
      if (mb_per_s.empty()) return 0;
      std::vector<double> v = mb_per_s;
      std::sort(v.begin(), v.end());
      const std::size_t n = v.size();
      return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    }
  };
  const std::map<std::string, Result>& results() const { return results_; }

 private:
  std::map<std::string, Result> results_;
};

std::string default_folder() {
  if (const char* e = std::getenv("TROUPE_DATA"); e != nullptr && *e != '\0')
    return (fs::path(e) / "mocap" / "bandai2").string();
  return TROUPE_BENCH_BVH_DIR;
}

bool load_corpus(const std::string& folder) {
  Corpus& c = corpus();
  c.folder = folder;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    std::fprintf(stderr, "bench_bvh_parse: not a folder: %s\n", folder.c_str());
    return false;
  }
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file() && e.path().extension() == ".bvh") c.paths.push_back(e.path().string());
  std::sort(c.paths.begin(), c.paths.end());
  if (c.paths.empty()) {
    std::fprintf(stderr, "bench_bvh_parse: no .bvh files in %s\n", folder.c_str());
    return false;
  }
  try {
    for (const auto& p : c.paths) {
      c.bytes.push_back(troupe::base::read_file(p));
      c.total_bytes += static_cast<std::int64_t>(c.bytes.back().size());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_bvh_parse: %s\n", e.what());
    return false;
  }
  return true;
}

void print_summary(const CollectingReporter& reporter) {
  const auto& res = reporter.results();
  const auto get = [&](const char* name) -> const CollectingReporter::Result* {
    const auto it = res.find(name);
    return it == res.end() ? nullptr : &it->second;
  };
  const char* names[] = {"troupe/parse_bvh", "troupe/read_bvh_file", "assimp/ReadFileFromMemory", "assimp/ReadFile"};
  const Corpus& c = corpus();
  std::printf("\nBVH parse throughput: %zu files, %.1f MB (1 MB = 10^6 bytes) in %s\n", c.paths.size(),
              static_cast<double>(c.total_bytes) / 1e6, c.folder.c_str());
  std::printf("median over %d repetitions of one pass over all files, wall time\n\n", kRepetitions);
  std::printf("  %-28s %10s %10s %12s\n", "reader", "MB/s", "s/pass", "frames");
  for (const char* n : names) {
    const auto* r = get(n);
    if (r == nullptr) continue;
    if (!r->error.empty()) {
      std::printf("  %-28s  error: %s\n", n, r->error.c_str());
      continue;
    }
    const double m = r->median();
    std::printf("  %-28s %10.1f %10.3f %12lld\n", n, m, m > 0 ? static_cast<double>(c.total_bytes) / 1e6 / m : 0.0,
                static_cast<long long>(r->frames));
  }
  std::printf("\n");
  const auto ratio = [&](const char* label, const char* ours, const char* theirs) {
    const auto* a = get(ours);
    const auto* b = get(theirs);
    if (a == nullptr || b == nullptr || a->median() <= 0 || b->median() <= 0) {
      std::printf("  %-28s n/a (not run or failed)\n", label);
      return;
    }
    const double q = a->median() / b->median();
    std::printf("  %-28s %9.2fx  (target >= %.0fx: %s)%s\n", label, q, kTargetRatio,
                q >= kTargetRatio ? "met" : "NOT met", a->frames == b->frames ? "" : "  [frame totals differ!]");
  };
  std::printf("  ratio troupe / Assimp\n");
  ratio("from memory", "troupe/parse_bvh", "assimp/ReadFileFromMemory");
  ratio("from file", "troupe/read_bvh_file", "assimp/ReadFile");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // removes the --benchmark_* flags
  if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
    std::fprintf(stderr, "usage: %s [benchmark flags] [FOLDER with .bvh files]\n", argv[0]);
    return 2;
  }
  Assimp::DefaultLogger::kill();  // Assimp's null logger: no log output
  if (!load_corpus(argc == 2 ? argv[1] : default_folder())) return 1;

  for (const auto& [name, fn] : std::vector<std::pair<const char*, void (*)(benchmark::State&)>>{
           {"troupe/parse_bvh", troupe_parse_memory},
           {"troupe/read_bvh_file", troupe_read_file},
           {"assimp/ReadFileFromMemory", assimp_read_memory},
           {"assimp/ReadFile", assimp_read_file}})
    benchmark::RegisterBenchmark(name, fn)
        ->Iterations(1)
        ->Repetitions(kRepetitions)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);

  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_summary(reporter);
  benchmark::Shutdown();
  return 0;
}
