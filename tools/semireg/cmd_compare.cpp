// semireg compare REFERENCE TEST: the Metro distance between two meshes (docs/compare.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "memory_option.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/compare.hpp"

namespace semireg::tool {
namespace {

struct CompareArgs {
  std::string reference;
  std::string test;
  domain::CompareOptions options;
  bool json = false;
  bool no_vertices = false;
  domain::ReadOptions read;  // both meshes
};

void print_row(const char* name, const domain::CompareResult& r, double mean, double rms,
               double max) {
  std::printf("  %-16s %13.6g %13.6g %13.6g    %9.5f %9.5f %9.5f\n", name, mean, rms, max,
              r.percent(mean), r.percent(rms), r.percent(max));
}

void print_worst(const char* name, const domain::CompareResult& r,
                 const domain::OneSidedDistance& d) {
  if (d.worst.empty()) return;
  std::printf("\nfarthest   %s (one per 1 %% of the diagonal)\n", name);
  for (const domain::FarPoint& q : d.worst) {
    std::printf("  %9.5f %%  at (%.6g, %.6g, %.6g)", r.percent(q.distance), q.point.x(),
                q.point.y(), q.point.z());
    if (q.vertex >= 0)
      std::printf(" vertex %d", q.vertex);
    else
      std::printf(" face %d", q.face);
    std::printf(", closest (%.6g, %.6g, %.6g) face %d\n", q.closest.x(), q.closest.y(),
                q.closest.z(), q.closest_face);
  }
  std::printf("\n");
}

int run_compare(const CompareArgs& a) {
  a.options.validate();
  Timer timer;
  progress("compare", "reading " + a.reference);
  domain::ValidationReport ref_report, test_report;
  const domain::TriMesh reference = domain::load_mesh(a.reference, a.read, &ref_report);
  progress("compare", "reading " + a.test);
  const domain::TriMesh test = domain::load_mesh(a.test, a.read, &test_report);
  const double load_seconds = timer.seconds();

  const domain::CompareResult r = domain::compare_meshes(reference, test, a.options);
  std::vector<std::string> warnings = with_reading_warnings(a.reference, ref_report.read, {});
  if (a.test != a.reference) warnings = with_reading_warnings(a.test, test_report.read, warnings);
  print_warnings("compare", warnings);

  if (a.json) {
    nlohmann::json j = nlohmann::json::parse(r.to_json());
    j["reference"] = {{"file", a.reference},
                      {"vertices", reference.num_vertices()},
                      {"faces", reference.num_faces()}};
    j["test"] = {{"file", a.test}, {"vertices", test.num_vertices()}, {"faces", test.num_faces()}};
    j["options"] = {{"samples_per_face", a.options.samples_per_face},
                    {"min_samples", a.options.min_samples},
                    {"seed", a.options.seed},
                    {"include_vertices", a.options.include_vertices},
                    {"worst", a.options.worst},
                    {"strict", a.read.strict}};
    j["load_seconds"] = load_seconds;
    std::printf("%s\n", json_text(j, 2).c_str());  // file names need not be UTF-8
    return kOk;
  }
  std::printf("reference  %s (%d vertices, %d faces)\n", a.reference.c_str(),
              reference.num_vertices(), reference.num_faces());
  std::printf("test       %s (%d vertices, %d faces)\n", a.test.c_str(), test.num_vertices(),
              test.num_faces());
  std::printf("diagonal   %.6g (reference bounding box; percentages below are of it)\n",
              r.diagonal);
  std::printf("samples    %ld + %ld vertices on the reference, %ld + %ld on the test (seed %llu)\n",
              r.reference_to_test.num_samples, r.reference_to_test.num_vertices,
              r.test_to_reference.num_samples, r.test_to_reference.num_vertices,
              static_cast<unsigned long long>(a.options.seed));
  std::printf("\n  %-16s %13s %13s %13s    %9s %9s %9s\n", "distance", "mean", "rms", "max",
              "mean %", "rms %", "max %");
  print_row("reference->test", r, r.reference_to_test.mean, r.reference_to_test.rms,
            r.reference_to_test.max);
  print_row("test->reference", r, r.test_to_reference.mean, r.test_to_reference.rms,
            r.test_to_reference.max);
  print_row("symmetric", r, r.mean, r.rms, r.hausdorff);
  std::printf("\nHausdorff  %.6g (%.5f %% of the diagonal)\n", r.hausdorff, r.percent(r.hausdorff));
  if (std::isfinite(r.psnr))
    std::printf("PSNR       %.2f dB (20 log10(diagonal / symmetric rms))\n", r.psnr);
  else
    std::printf("PSNR       inf (the surfaces coincide at every sample)\n");
  print_worst("reference->test", r, r.reference_to_test);
  print_worst("test->reference", r, r.test_to_reference);
  std::printf("time       %.2f s compare, %.2f s reading\n", r.seconds, load_seconds);
  return kOk;
}

const Register reg(
    "compare", "Metro distance between two meshes: mean, RMS, Hausdorff, PSNR",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<CompareArgs>();
      sub.add_option("reference", a->reference, "Reference mesh (its diagonal is the unit)")
          ->required();
      sub.add_option("test", a->test, "Mesh compared with the reference")->required();
      sub.add_option("--samples", a->options.min_samples,
                     "Minimum number of area samples per surface")
          ->check(CLI::Range(1L, 1000000000L))
          ->capture_default_str();
      sub.add_option("--samples-per-face", a->options.samples_per_face,
                     "Area samples per face on average (the total is at least --samples)")
          ->check(CLI::Range(0, 10000))
          ->capture_default_str();
      sub.add_option("--seed", a->options.seed, "Random seed of the sampling")
          ->capture_default_str();
      // A bool, not an int64 callback: "--no-vertices=abc" ended in std::terminate (stoll).
      sub.add_flag("--no-vertices", a->no_vertices,
                   "Do not add the vertices as extra samples for the max");
      sub.add_option("--worst", a->options.worst,
                     "List the N farthest points of each side, one per 1 % of the diagonal")
          ->check(CLI::Range(0, 1000))
          ->capture_default_str();
      sub.add_flag("--json", a->json, "Print the result as JSON");
      add_strict_flag(sub, a->read);
      add_max_memory_option(sub);
      return [a] {
        a->options.include_vertices = !a->no_vertices;
        return run_compare(*a);
      };
    });

}  // namespace
}  // namespace semireg::tool
