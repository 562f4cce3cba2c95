#include "ncslam/sim/trfe_shape.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>

#include "ncslam/sim/trfe_augment.h"

namespace ncslam::sim {
namespace {

Eigen::Vector3d Corner(const io::Mesh& mesh, int triangle, int k) {
  return mesh.vertices.row(mesh.triangles(triangle, k)).transpose();
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Welds positions equal to 1e-7 model radii into one id each (0, 1, ... in order of first use),
// so that corners of triangles that do not share vertex indices are matched.
class CornerWelder {
 public:
  explicit CornerWelder(double radius) : quantum_(1e-7 * radius) {}
  int Id(const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p / quantum_;
    const std::array<long long, 3> key{std::llround(q.x()), std::llround(q.y()),
                                       std::llround(q.z())};
    return ids_.emplace(key, static_cast<int>(ids_.size())).first->second;
  }
  int size() const { return static_cast<int>(ids_.size()); }

 private:
  double quantum_;
  std::map<std::array<long long, 3>, int> ids_;
};

// Per triangle: whether another triangle has the same three corners (welded): a two-faced sheet
// (a dish) whose back side is that triangle, so its own back side must not be sampled again.
std::vector<bool> TrianglesWithTwin(const io::Mesh& mesh, double radius) {
  CornerWelder welder(radius);
  std::map<std::array<int, 3>, int> count;
  std::vector<std::array<int, 3>> keys(mesh.NumTriangles());
  for (int t = 0; t < mesh.NumTriangles(); ++t) {
    for (int k = 0; k < 3; ++k) keys[t][k] = welder.Id(Corner(mesh, t, k));
    std::sort(keys[t].begin(), keys[t].end());
    ++count[keys[t]];
  }
  std::vector<bool> twin(mesh.NumTriangles());
  for (int t = 0; t < mesh.NumTriangles(); ++t) twin[t] = count[keys[t]] > 1;
  return twin;
}

// Per triangle: +1 / -1 on a deployed panel of the +Y / -Y wing, 0 otherwise (see the header).
std::vector<std::int8_t> WingOfTriangles(const SpacecraftModel& model, double radius) {
  const io::Mesh& mesh = model.mesh;
  std::vector<std::int8_t> wing(mesh.NumTriangles(), 0);
  // Weld the vertices of solar-cell triangles at equal positions, then join triangles sharing one.
  CornerWelder welder(radius);
  std::vector<int> cells, corner_ids;
  for (int t = 0; t < mesh.NumTriangles(); ++t) {
    if (model.materials[model.triangle_material[t]].kind != SurfaceKind::kSolarCell) continue;
    cells.push_back(t);
    for (int k = 0; k < 3; ++k) corner_ids.push_back(welder.Id(Corner(mesh, t, k)));
  }
  std::vector<int> parent(welder.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t c = 0; c < cells.size(); ++c) {
    for (int k = 1; k < 3; ++k) {
      parent[Find(parent, corner_ids[3 * c + k])] = Find(parent, corner_ids[3 * c]);
    }
  }
  std::map<int, Eigen::AlignedBox3d> parts;
  for (size_t c = 0; c < cells.size(); ++c) {
    Eigen::AlignedBox3d& box = parts[Find(parent, corner_ids[3 * c])];
    for (int k = 0; k < 3; ++k) box.extend(Corner(mesh, cells[c], k));
  }
  for (size_t c = 0; c < cells.size(); ++c) {
    const Eigen::AlignedBox3d& box = parts[Find(parent, corner_ids[3 * c])];
    const Eigen::Vector3d extent = box.sizes();
    if (extent.y() <= std::min(extent.x(), extent.z())) continue;  // body-mounted on a +-Y face
    if (box.min().y() > 0.0) wing[cells[c]] = 1;
    if (box.max().y() < 0.0) wing[cells[c]] = -1;
  }
  return wing;
}

// Area-weighted centroids of the +Y ([0]) and -Y ([1]) wings' panel triangles.
std::array<Eigen::Vector3d, 2> PanelCentroids(const io::Mesh& mesh,
                                              const std::vector<std::int8_t>& triangle_wing) {
  std::array<Eigen::Vector3d, 2> centroids{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> area{0.0, 0.0};
  for (int t = 0; t < mesh.NumTriangles(); ++t) {
    if (triangle_wing[t] == 0) continue;
    const int w = triangle_wing[t] > 0 ? 0 : 1;
    const Eigen::Vector3d a = Corner(mesh, t, 0), b = Corner(mesh, t, 1), c = Corner(mesh, t, 2);
    const double triangle_area = 0.5 * (b - a).cross(c - a).norm();
    centroids[w] += triangle_area * (a + b + c) / 3.0;
    area[w] += triangle_area;
  }
  for (int w = 0; w < 2; ++w) {
    if (area[w] > 0.0) centroids[w] /= area[w];
  }
  return centroids;
}

// Exactly n area-uniform samples and their triangles: systematic sampling along the cumulative
// area, each sample uniform in its triangle (as eval::SampleSurface, which keeps no triangles).
void SampleTriangles(const SpacecraftModel& model, int n, std::mt19937_64& rng,
                     std::vector<Eigen::Vector3d>* points, std::vector<int>* triangles) {
  const io::Mesh& mesh = model.mesh;
  std::vector<double> cumulative_area(mesh.NumTriangles());
  double area = 0.0;
  for (int t = 0; t < mesh.NumTriangles(); ++t) {
    const Eigen::Vector3d a = Corner(mesh, t, 0), b = Corner(mesh, t, 1), c = Corner(mesh, t, 2);
    area += 0.5 * (b - a).cross(c - a).norm();
    cumulative_area[t] = area;
  }
  if (!(area > 0.0)) {
    throw std::invalid_argument("MakeTrfeShape: model '" + model.name + "' has no surface area");
  }
  const double step = area / n, start = TrfeUniform(rng);
  int triangle = 0;
  for (int k = 0; k < n; ++k) {
    const double position = (k + start) * step;
    while (triangle + 1 < mesh.NumTriangles() && cumulative_area[triangle] <= position) ++triangle;
    const double s = std::sqrt(TrfeUniform(rng)), r = TrfeUniform(rng);
    points->push_back((1.0 - s) * Corner(mesh, triangle, 0) +
                      s * (1.0 - r) * Corner(mesh, triangle, 1) +
                      s * r * Corner(mesh, triangle, 2));
    triangles->push_back(triangle);
  }
}

}  // namespace

TrfeSamples TrfeSamples::Rows(const std::vector<int>& indices) const {
  TrfeSamples out;
  const int n = static_cast<int>(indices.size());
  out.points.resize(n, 3);
  out.normals.resize(n, 3);
  out.wing.resize(n);
  out.part.resize(n);
  for (int r = 0; r < n; ++r) {
    out.points.row(r) = points.row(indices[r]);
    out.normals.row(r) = normals.row(indices[r]);
    out.wing[r] = wing[indices[r]];
    out.part[r] = part[indices[r]];
  }
  return out;
}

TrfeShape MakeTrfeShape(ShapeCategory category, unsigned seed, const TrfeShapeOptions& options) {
  return MakeTrfeShape(MakeRandomSpacecraft(category, seed), category, options);
}

TrfeShape MakeTrfeShape(const SpacecraftModel& model, ShapeCategory category,
                        const TrfeShapeOptions& options) {
  if (options.num_samples < 1 || options.hidden_test_rays < 1 || !(options.ray_offset >= 0.0)) {
    throw std::invalid_argument(
        "MakeTrfeShape: num_samples and hidden_test_rays must be positive and ray_offset "
        "non-negative");
  }
  model.Validate();
  const io::Mesh& mesh = model.mesh;
  TrfeShape shape;
  shape.name = model.name;
  shape.category = category;
  shape.symmetries = model.symmetries;
  shape.radius = mesh.NumVertices() > 0 ? mesh.vertices.rowwise().norm().maxCoeff() : 0.0;
  std::vector<Eigen::Vector3d> points;
  std::vector<int> triangles;
  // Separate streams, so that the positions do not depend on remove_hidden.
  std::mt19937_64 rng(options.sampling_seed), ray_rng(options.sampling_seed + 1),
      back_ray_rng(options.sampling_seed + 2);
  SampleTriangles(model, options.num_samples, rng, &points, &triangles);
  const std::vector<std::int8_t> triangle_wing = WingOfTriangles(model, shape.radius);
  shape.panel_centroids = PanelCentroids(mesh, triangle_wing);
  auto scene = std::make_shared<EmbreeScene>(mesh);

  const std::vector<bool> twin =
      options.back_faces ? TrianglesWithTwin(mesh, shape.radius) : std::vector<bool>();
  const double offset = options.ray_offset * shape.radius;
  std::vector<int> kept;
  std::vector<Eigen::Vector3d> normals;
  for (int k = 0; k < options.num_samples; ++k) {
    const int t = triangles[k];
    const Eigen::Vector3d n = (Corner(mesh, t, 1) - Corner(mesh, t, 0))
                                  .cross(Corner(mesh, t, 2) - Corner(mesh, t, 0))
                                  .normalized();
    if (options.remove_hidden &&
        !ReachableFromOutside(*scene, points[k], n, offset, options.hidden_test_rays, ray_rng)) {
      ++shape.num_hidden;
    } else {
      kept.push_back(k);
      normals.push_back(n);
    }
    if (options.remove_hidden && options.back_faces && !twin[t] &&
        ReachableFromOutside(*scene, points[k], -n, offset, options.hidden_test_rays,
                             back_ray_rng)) {
      ++shape.num_back_faces;
      kept.push_back(k);
      normals.push_back(-n);
    }
  }
  if (kept.empty()) {
    throw std::invalid_argument("MakeTrfeShape: no sample of model '" + model.name +
                                "' is reachable from outside");
  }
  const int num_kept = static_cast<int>(kept.size());
  shape.samples.points.resize(num_kept, 3);
  shape.samples.normals.resize(num_kept, 3);
  shape.samples.wing.resize(num_kept);
  shape.samples.part.resize(num_kept);
  for (int i = 0; i < num_kept; ++i) {
    const int t = triangles[kept[i]];
    shape.samples.points.row(i) = points[kept[i]].transpose();
    shape.samples.normals.row(i) = normals[i].transpose();
    shape.samples.wing[i] = triangle_wing[t];
    shape.samples.part[i] = model.triangle_part.empty() ? -1 : model.triangle_part[t];
  }
  shape.scene = std::move(scene);
  return shape;
}

}  // namespace ncslam::sim
