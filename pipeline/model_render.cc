#include "ncslam/pipeline/model_render.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "ncslam/pipeline/png_file.h"
#include "ncslam/sim/embree_scene.h"

namespace ncslam {
namespace {

constexpr int kPanel = 480;  // pixels, square panels
constexpr double kFovRad = 40.0 * M_PI / 180.0;

struct View {
  Eigen::Matrix3d R_obj_cam;  // columns: camera x, y, z in the object frame
  Eigen::Vector3d centre_obj;
  double focal = 0.0;
};

View MakeView(const io::Mesh& framing, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d lo = framing.vertices.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = framing.vertices.colwise().maxCoeff().transpose();
  const Eigen::Vector3d target = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-3);
  const Eigen::Vector3d z = -direction.normalized();  // optical axis, towards the object
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  View view;
  view.R_obj_cam << x, z.cross(x), z;
  view.centre_obj = target - z * (radius / std::sin(0.5 * kFovRad));
  view.focal = 0.5 * kPanel / std::tan(0.5 * kFovRad);
  return view;
}

cv::Mat RenderPanel(const io::Mesh& mesh, const View& view) {
  cv::Mat panel(kPanel, kPanel, CV_8UC3, cv::Scalar(24, 24, 24));
  if (mesh.NumTriangles() == 0) return panel;
  const sim::EmbreeScene scene(mesh);
  const Eigen::Vector3d light = view.R_obj_cam * Eigen::Vector3d(-0.3, -0.5, -1.0).normalized();
  for (int v = 0; v < kPanel; ++v) {
    for (int u = 0; u < kPanel; ++u) {
      const Eigen::Vector3d ray_cam((u - 0.5 * kPanel) / view.focal,
                                    (v - 0.5 * kPanel) / view.focal, 1.0);
      const Eigen::Vector3d ray = view.R_obj_cam * ray_cam;
      sim::RayHit hit;
      if (!scene.Intersect(view.centre_obj, ray, &hit)) continue;
      Eigen::Vector3d colour(0.75, 0.75, 0.75);
      if (mesh.HasColors()) {
        const double b[3] = {1.0 - hit.barycentric_u - hit.barycentric_v, hit.barycentric_u,
                             hit.barycentric_v};
        colour.setZero();
        for (int k = 0; k < 3; ++k) {
          colour += b[k] *
                    mesh.colors.row(mesh.triangles(hit.triangle, k)).cast<double>().transpose() /
                    255.0;
        }
      }
      // Two-sided Lambertian: the inside of an open mesh is visible through its holes.
      const double shade = 0.25 + 0.75 * std::abs(hit.normal.dot(light));
      const Eigen::Vector3d c = (shade * colour).cwiseMin(1.0) * 255.0;
      panel.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(c.z()), static_cast<uchar>(c.y()),
                                            static_cast<uchar>(c.x()));
    }
  }
  return panel;
}

void Label(cv::Mat& image, const std::string& text, int x, int y) {
  cv::putText(image, text, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
}

}  // namespace

void WriteModelComparison(const std::filesystem::path& path, const io::Mesh& estimate,
                          const io::Mesh& truth, const Eigen::Vector3d& view_direction,
                          const std::string& title) {
  const bool has_truth = truth.NumVertices() > 0;
  const io::Mesh& framing = has_truth ? truth : estimate;
  if (framing.NumVertices() == 0) return;
  const View view = MakeView(framing, view_direction);
  const int panels = has_truth ? 2 : 1;
  cv::Mat image(kPanel + 40, panels * kPanel, CV_8UC3, cv::Scalar(24, 24, 24));
  RenderPanel(estimate, view).copyTo(image(cv::Rect(0, 40, kPanel, kPanel)));
  Label(image, title, 8, 16);
  Label(image, "reconstructed (model.ply)", 8, 34);
  if (has_truth) {
    RenderPanel(truth, view).copyTo(image(cv::Rect(kPanel, 40, kPanel, kPanel)));
    Label(image, "ground truth (model/mesh.ply)", kPanel + 8, 34);
  }
  WritePngAtomically(path, image, "the model render");
}

}  // namespace ncslam
