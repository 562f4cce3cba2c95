// Benchmark of the generator's renderer (issue target: >= 30 frames/s at 640x480 on the 2-core
// machine): a ~10k-triangle spacecraft-like mesh (an icosphere bus of 5120 triangles and two
// wings of 200 small boxes each, 4800 triangles) covering about a third of the image, with
// Blinn-Phong shading, sun shadows (one shadow ray per lit hit), Earth-shine and the star field.
//
//   build/bench/ncslam_bench_render --benchmark_repetitions=5
//
// Arguments: number of threads (1, 2) and samples per pixel (1; 4 = 2x2 supersampling, for
// reference). The `fps` counter is frames per wall-clock second.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <utility>

#include "ncslam/eval/primitive_meshes.h"
#include "ncslam/sim/renderer.h"

namespace ncslam::sim {
namespace {

void Append(const io::Mesh& part, const Eigen::Vector3d& offset, io::Mesh* mesh) {
  const int nv = mesh->NumVertices(), nt = mesh->NumTriangles();
  mesh->vertices.conservativeResize(nv + part.NumVertices(), 3);
  mesh->vertices.bottomRows(part.NumVertices()) = part.vertices.rowwise() + offset.transpose();
  mesh->triangles.conservativeResize(nt + part.NumTriangles(), 3);
  mesh->triangles.bottomRows(part.NumTriangles()) = part.triangles.array() + nv;
}

SpacecraftModel MakeBenchModel() {
  SpacecraftModel model;
  model.name = "bench";
  Append(eval::MakeIcosphere(0.9, 4), Eigen::Vector3d::Zero(), &model.mesh);
  std::vector<int> materials(model.mesh.NumTriangles(), 0);
  // Each wing: 10 x 20 cells of 0.14 x 0.09 x 0.02 m, spaced 0.15 x 0.1 m, along +-Y from
  // y = 1.0.
  const io::Mesh cell = eval::MakeBox({0.14, 0.09, 0.02});
  for (double side : {-1.0, 1.0}) {
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 20; ++j) {
        Append(cell, {-0.675 + 0.15 * i, side * (1.05 + 0.1 * j), 0.0}, &model.mesh);
      }
    }
  }
  materials.resize(model.mesh.NumTriangles(), 1);
  model.triangle_material = std::move(materials);
  model.materials = {Material::Plain("bus", {0.8, 0.6, 0.2}, 0.6, 40.0),
                     Material::Plain("cells", {0.05, 0.08, 0.25}, 0.3, 60.0)};
  model.symmetries = {SE3::Identity()};
  return model;
}

void BM_Render(benchmark::State& state) {
  const Renderer renderer(MakeBenchModel());
  const PinholeCamera camera = PinholeCamera::FromFov(640, 480, 50.0 * M_PI / 180.0);
  // Seen obliquely from 5 m, so the wings shadow part of the bus and of each other.
  const Eigen::Matrix3d R_cam_obj = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) *
                                     Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
                                        .toRotationMatrix();
  const SE3 T_cam_obj(R_cam_obj, {0.0, 0.0, 5.0});
  RenderSettings settings;
  settings.sun_direction_cam = Eigen::Vector3d(0.5, -0.6, -0.6).normalized();
  settings.num_threads = static_cast<int>(state.range(0));
  settings.samples_per_pixel = static_cast<int>(state.range(1));
  RenderedFrame frame;  // reused, as the sequence writer does
  for (auto _ : state) {
    renderer.Render(camera, T_cam_obj, settings, &frame);
    benchmark::DoNotOptimize(frame.rgb.data());
  }
  double coverage = 0.0;
  for (std::uint8_t m : frame.mask) coverage += m != 0;
  coverage /= static_cast<double>(frame.mask.size());
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["coverage"] = coverage;
  state.counters["triangles"] = MakeBenchModel().mesh.NumTriangles();
}
BENCHMARK(BM_Render)
    ->ArgNames({"threads", "spp"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({2, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace ncslam::sim

BENCHMARK_MAIN();
