#include "semireg/multires/synthesis.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <string>

#include "semireg/domain/core/error.hpp"

namespace semireg::multires {

namespace {
void check_rows(const Eigen::MatrixX3d& m, int expected, const std::string& what) {
  if (m.rows() != expected)
    throw InvalidInput("synthesis: " + what + " has " + std::to_string(m.rows()) +
                       " rows, expected " + std::to_string(expected));
  if (!m.allFinite()) throw InvalidInput("synthesis: " + what + " has non-finite values");
}
void check_level(const LoopRefiner& r, int level) {
  if (level < 1 || level >= r.num_levels())
    throw InvalidOptions("synthesis: detail level " + std::to_string(level) + " outside [1, " +
                         std::to_string(r.num_levels() - 1) + "]");
}
}  // namespace

std::vector<Frame> detail_frames(const LoopRefiner& refiner, int level,
                                 const Eigen::MatrixX3d& predicted) {
  check_level(refiner, level);
  check_rows(predicted, refiner.num_vertices(level),
             "predicted control points of level " + std::to_string(level));
  Eigen::MatrixX3d normals;
  refiner.limit_at(level, predicted, nullptr, &normals);
  std::vector<Frame> frames(static_cast<size_t>(predicted.rows()));
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(predicted.rows()), 4096),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int v = range.begin(); v < range.end(); ++v) {
                        const int w = refiner.first_neighbor(level, v);
                        Vec3 ref = (predicted.row(w) - predicted.row(v)).transpose();
                        frames[static_cast<size_t>(v)] =
                            make_frame(normals.row(v).transpose(), ref);
                      }
                    });
  return frames;
}

Eigen::MatrixX3d encode_details(const LoopRefiner& refiner, int level,
                                const Eigen::MatrixX3d& coarser, const Eigen::MatrixX3d& control) {
  check_level(refiner, level);
  check_rows(control, refiner.num_vertices(level),
             "control points of level " + std::to_string(level));
  Eigen::MatrixX3d predicted = refiner.refine(level - 1, coarser);
  std::vector<Frame> frames = detail_frames(refiner, level, predicted);
  Eigen::MatrixX3d d(control.rows(), 3);
  for (Eigen::Index v = 0; v < control.rows(); ++v)
    d.row(v) = frames[static_cast<size_t>(v)]
                   .to_local((control.row(v) - predicted.row(v)).transpose())
                   .transpose();
  return d;
}

Eigen::MatrixX3d decode_level(const LoopRefiner& refiner, int level,
                              const Eigen::MatrixX3d& coarser, const Eigen::MatrixX3d& details) {
  check_level(refiner, level);
  check_rows(details, refiner.num_vertices(level), "details of level " + std::to_string(level));
  Eigen::MatrixX3d p = refiner.refine(level - 1, coarser);
  std::vector<Frame> frames = detail_frames(refiner, level, p);
  for (Eigen::Index v = 0; v < p.rows(); ++v)
    p.row(v) += frames[static_cast<size_t>(v)].to_world(details.row(v).transpose()).transpose();
  return p;
}

std::vector<Eigen::MatrixX3d> synthesize(const LoopRefiner& refiner, const Eigen::MatrixX3d& level0,
                                         const std::vector<Eigen::MatrixX3d>& details,
                                         int to_level) {
  if (to_level < 0) to_level = refiner.num_levels() - 1;
  if (to_level >= refiner.num_levels())
    throw InvalidOptions("synthesis: level " + std::to_string(to_level) +
                         " beyond the finest level " + std::to_string(refiner.num_levels() - 1));
  if (static_cast<int>(details.size()) < to_level + 1)
    throw InvalidInput("synthesis: details for " + std::to_string(details.size()) +
                       " levels, need " + std::to_string(to_level + 1));
  check_rows(level0, refiner.num_vertices(0), "level-0 control points");
  std::vector<Eigen::MatrixX3d> out;
  out.reserve(static_cast<size_t>(to_level) + 1);
  out.push_back(level0);
  for (int j = 1; j <= to_level; ++j)
    out.push_back(decode_level(refiner, j, out.back(), details[static_cast<size_t>(j)]));
  return out;
}

}  // namespace semireg::multires
