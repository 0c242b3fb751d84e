// The image-space stages on one flat domain, shared by the main path and the zoom lenses.
#include "semireg/domain/decompose/flat_domain.hpp"

#include <utility>

#include "decompose/crease_alignment.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/decompose_observer.hpp"

namespace semireg::domain {
namespace {

void add_warnings(DecomposeReport& report, const std::string& stage,
                  const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) report.warnings.push_back(stage + ": " + w);
}

// §5: the severely compressed parts decomposed on their own, curves merged.
void run_zoom_lens(const FlatDomain& domain, const DecomposeOptions& options,
                   DecomposeReport& report, DecomposeObserver* observer, const std::string& stage,
                   FlatDecomposition& flat) {
  progress(stage, "zoom lens");
  try {
    flat.zoom = apply_zoom_lens(domain, flat.image, flat.regions, options, &report.zoom);
  } catch (const InvalidOptions&) {
    throw;
  } catch (const Error& e) {
    // A lens stage after the lens's own decomposition failed (the merge): no lens, said so.
    flat.zoom = {};
    report.warnings.push_back(coded_warning("zoom.not-applied",
                                            std::string("zoom_lens: not applied (") + e.what() +
                                                "): compressed parts get no regions of their own",
                                            "Compare with --zoom-lens 0"));
  }
  add_warnings(report, "zoom_lens", report.zoom.warnings);
  progress("zoom_lens", report.zoom.brief());
  if (observer) observer->zoom_lens(flat.image, flat.zoom);
}

void extract_plain_curves(const FlatDomain& domain, const DecomposeOptions& options,
                          DecomposeReport& report, const std::string& stage,
                          FlatDecomposition& flat) {
  progress(stage, "edge curves");
  flat.network = extract_edge_curves(flat.regions, flat.image, domain.cut, domain.param.uv,
                                     options.curves, &report.curves);
}

}  // namespace

FlatDomain::FlatDomain(CutMesh c, Parameterization p, double d)
    : cut(std::move(c)), param(std::move(p)), inverse(cut, param), diagonal(d) {}

FlatDecomposition decompose_flat(const FlatDomain& domain, const DecomposeOptions& options,
                                 DecomposeReport& report, DecomposeObserver* observer,
                                 const std::string& stage) {
  FlatDecomposition flat;
  progress(stage, "shape image");
  flat.image = render_shape_image(domain.cut, domain.param, options.image, &report.image);
  add_warnings(report, "shape_image", report.image.warnings);
  if (observer) observer->shape_image(flat.image);

  progress(stage, "quantize");
  flat.regions =
      quantize(flat.image, domain.cut, domain.param.uv, options.quantize, &report.quantize);
  if (!domain.input_patch.empty()) {  // sharp curves are region boundaries
    detail::split_regions_at_patches(flat.regions, flat.image, domain.cut, domain.input_patch,
                                     options.quantize.min_region_area_fraction);
    report.quantize.num_regions = flat.regions.num_regions;
  }
  add_warnings(report, "quantize", report.quantize.warnings);
  if (observer) observer->regions(domain, flat.regions);

  // The lens would replace the regions of its parts by its own, which know nothing of the
  // sharp curves: with sharp curves to follow, no lens.
  if (options.zoom.compression > 0.0 && domain.input_patch.empty())
    run_zoom_lens(domain, options, report, observer, stage, flat);
  // The plain curves only without a lens (at 1.2M faces an extraction takes ~0.9 s); the
  // fallback below extracts them when the merged curves fail.
  if (flat.zoom.applied)
    report.curves = flat.zoom.curves_report;
  else
    extract_plain_curves(domain, options, report, stage, flat);
  return flat;
}

void drop_zoom_lens(const FlatDomain& domain, const DecomposeOptions& options,
                    DecomposeReport& report, FlatDecomposition& flat, const std::string& stage) {
  flat.zoom.applied = false;
  extract_plain_curves(domain, options, report, stage, flat);
}

}  // namespace semireg::domain
