// Writes the seed corpus of the fuzz targets, OUT/<name>/seed-*, with the project's own writers
// (and a few hand-written variants the writers do not produce: comments, ascii and big-endian
// PLY, BundleSDF-style numbers). Small valid files: the fuzzer mutates them.
//   ncslam_fuzz_make_seed_corpus tests/fuzz/corpus
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "ncslam/frontends/tracker_config.h"
#include "ncslam/io/camera_io.h"
#include "ncslam/io/matrix_text.h"
#include "ncslam/io/ply_writer.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/io/sequence_meta.h"
#include "ncslam/io/symmetry_io.h"
#include "ncslam/io/tum_trajectory.h"

namespace {

namespace fs = std::filesystem;
using namespace ncslam;

class Corpus {
 public:
  Corpus(const fs::path& root, const std::string& name) : dir_(root / name) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  // The path of the next seed, for the project's writers.
  fs::path Next() { return dir_ / ("seed-" + std::to_string(count_++)); }
  void Add(const std::string& bytes) { io::WriteTextFile(Next(), bytes); }
  // An input that was a finding (docs/RELIABILITY.md), kept so that every run tries it again.
  void AddFinding(const std::string& name, const std::string& bytes) {
    io::WriteTextFile(dir_ / ("finding-" + name), bytes);
  }

 private:
  fs::path dir_;
  int count_ = 0;
};

std::string Png(const cv::Mat& image) {
  std::vector<uchar> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

io::Mesh Tetrahedron(bool colours, bool normals) {
  io::Mesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.triangles.resize(4, 3);
  mesh.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  if (colours) {
    mesh.colors.resize(4, 3);
    mesh.colors << 255, 0, 0, 0, 255, 0, 0, 0, 255, 128, 128, 128;
  }
  if (normals) {  // away from the centroid
    const Eigen::RowVector3d centroid = mesh.vertices.colwise().mean();
    mesh.normals = (mesh.vertices.rowwise() - centroid).rowwise().normalized();
  }
  return mesh;
}

uint32_t Crc32(const std::string& bytes) {  // PNG's (ISO 3309)
  uint32_t crc = 0xffffffffu;
  for (unsigned char byte : bytes) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// A valid PNG whose header claims width x height (its data is that of the 4x4 image).
std::string PngClaiming(const cv::Mat& image, uint32_t width, uint32_t height) {
  std::string png = Png(image);
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<char>(width >> (24 - 8 * i));
    png[20 + i] = static_cast<char>(height >> (24 - 8 * i));
  }
  const uint32_t crc = Crc32(png.substr(12, 17));  // "IHDR" and its 13 bytes
  for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
  return png;
}

// A binary big-endian PLY (the writer writes little-endian only): one triangle.
std::string BigEndianPly() {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&ply](const void* p, size_t n) {
    const char* bytes = static_cast<const char*>(p);
    for (size_t i = 0; i < n; ++i) ply += bytes[n - 1 - i];  // to big-endian (x86 host)
  };
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float v : xyz) put(&v, sizeof v);
  ply += '\x03';
  for (int i : {0, 1, 2}) put(&i, sizeof i);
  return ply;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR (tests/fuzz/corpus)\n", argv[0]);
    return 2;
  }
  const fs::path out = argv[1];
  const SE3 pose = SE3::Exp((Vector6d() << 0.1, -0.2, 0.75, 0.3, -0.1, 0.2).finished());
  const SE3 flip = SE3::Exp((Vector6d() << 0, 0, 0, 0, 0, M_PI).finished());

  Corpus pose_file(out, "pose_file");
  io::WritePoseFile(pose_file.Next(), pose);
  io::WritePoseFile(pose_file.Next(), SE3::Identity());
  pose_file.Add(
      "# T_cam_obj\n0.000000000000000000e+00 -1.000000000000000000e+00 0.0e+00 1.0e-01\n"
      "1.0e+00 0 0 0\n0 0 1 0.75\n0 0 0 1\n");

  Corpus camera(out, "camera_intrinsics");
  Eigen::Matrix3d K;
  K << 615.5, 0, 319.25, 0, 615.75, 239.5, 0, 0, 1;
  io::WriteCameraIntrinsics(camera.Next(), K);
  camera.Add("# fx 0 cx / 0 fy cy / 0 0 1\n500 0 2\n0 500 2 # square pixels\n0 0 1\n");

  Corpus meta(out, "sequence_meta");
  io::SequenceMeta full;
  full.object = "hubble";
  full.preset = "tumbling";
  full.seed = 7;
  full.sensor = "kinect-noise";
  io::WriteSequenceMeta(meta.Next(), full);
  io::WriteSequenceMeta(meta.Next(), io::SequenceMeta{});
  meta.Add("");
  meta.Add("depth_scale: 0.0001  # metres per unit\nfps: 10\n");

  Corpus ply(out, "ply");
  io::WritePly(ply.Next(), Tetrahedron(true, true), io::PlyEncoding::kBinary);
  io::WritePly(ply.Next(), Tetrahedron(false, false), io::PlyEncoding::kAscii);
  io::Mesh cloud = Tetrahedron(true, false);
  cloud.triangles.resize(0, 3);
  io::WritePly(ply.Next(), cloud, io::PlyEncoding::kAscii);
  ply.Add(BigEndianPly());
  ply.Add(
      "ply\r\nformat ascii 1.0\r\ncomment a quad, fan-triangulated\r\nelement vertex 4\r\n"
      "property double x\r\nproperty double y\r\nproperty double z\r\nproperty float red\r\n"
      "property float green\r\nproperty float blue\r\nelement face 1\r\n"
      "property list uchar uint vertex_index\r\nelement extra 1\r\nproperty short value\r\n"
      "end_header\r\n0 0 0 1 0 0\r\n1 0 0 0 1 0\r\n1 1 0 0 0 1\r\n0 1 0 0.5 0.5 0.5\r\n"
      "4 0 1 2 3\r\n7\r\n");

  ply.AddFinding("nan-list-length",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\nnan 0 1 2\n");

  Corpus symmetries(out, "symmetries");
  io::WriteSymmetries(symmetries.Next(), {flip});
  io::WriteSymmetries(symmetries.Next(), {SE3::Identity(), flip, flip * flip * flip});
  symmetries.Add("");

  Corpus tum(out, "tum_trajectory");
  io::WriteTumTrajectory(tum.Next(), {{0, pose}, {1, pose * flip}, {3, SE3::Identity()}}, 30.0);
  tum.Add(
      "# timestamp tx ty tz qx qy qz qw\n0.5 1 2 3 0 0 0 1\n\n1.0 1 2 3 0 0 0.70710678 "
      "0.70710678\n");

  Corpus run_states(out, "run_states");
  run_states.Add(
      "# ncslam track: the run's settings, timings and per-frame states\nstate: complete\n"
      "frames: 3\nstates:\n  tracking: 1\n  lost: 1\n  skipped: 1\n"
      "per_frame:  # frame, state, inliers, references, graph vertices/edges\n"
      "  - {frame: 0, state: initialised, inliers: 0, references: 0, vertices: 1, edges: 0, "
      "dense: 0, keyframe: true, ms: 12.5}\n"
      "  - {frame: 1, state: lost, inliers: 3, references: 1, vertices: 0, edges: 0, dense: 0, "
      "keyframe: false, ms: 3.25, note: \"no target depth\"}\n"
      "  - {frame: 2, state: skipped, inliers: 0, references: 0, vertices: 0, edges: 0, "
      "dense: 0, keyframe: false, ms: 0}\nconfig:\n  tracking:\n    memory_frames: 10\n");
  run_states.Add("# ncslam track: this run has not finished\nstate: running\nsequence: /data\n");
  run_states.AddFinding("frame-beyond-int",
                        "per_frame:\n  - {frame: 09999999999999999999, state: lost}\n");

  Corpus run_trf(out, "run_trf");
  run_trf.Add(
      "state: complete\npose_frame: trf  # poses are T_cam_trf = T_cam_srf * T_srf_trf\n"
      "trfe:\n  state: done\n  network: \"x\"\n  T_srf_trf:  # rows of the 4x4 transform\n"
      "    - [0, -1, 0, 0.5]\n    - [1, 0, 0, -0.25]\n    - [0, 0, 1, 2]\n    - [0, 0, 0, 1]\n"
      "  history:\n"
      "    - {after_frame: 40, trigger: \"coverage\", coverage: 0.15, keyframes: 6, category: "
      "nosym, confidence: 0.9, direction_confidence: 0.8, weight: 0.72, angle_to_fused_deg: "
      "179.5, supports: false, q_srf_trf: [0, 0, 1, 0]}\n"
      "    - {after_frame: 299, trigger: \"model mesh\", category: twofold, weight: 4, "
      "supports: true, q_srf_trf: [0, 0, 0.707107, 0.707107]}\n"
      "per_frame:\n  - {frame: 0, state: initialised}\n");
  run_trf.Add("state: complete\npose_frame: srf\ntrfe:\n  state: not run  # no weights\n");
  run_trf.Add("trfe:\n  ? {state: done}\n  : x\n  state: done\n");  // a mapping as a key

  Corpus config(out, "tracker_config");
  config.Add(TrackerConfigYaml(TrackerConfig{}, false));
  config.Add(
      "tracking:\n  memory_frames: 8\nfeatures:\n  detector: akaze\nransac:\n"
      "  max_iterations: 1000\n  confidence: 0.999\n");
  config.Add(
      "preprocess:\n  denoise:\n    enabled: false\n    radius: 3\n  max_depth: 40\n"
      "graph: {huber_width: 0.02, use_normals: true}\n");
  config.Add("");
  config.AddFinding("mapping-as-key", "features:\n  ? {detector: akaze}\n  : orb\n");
  config.AddFinding("alias-cycle", "tracking: &a {memory_frames: 3, again: *a}\n");
  std::string laughs = "l0: &l0 {memory_frames: 1}\n";  // 10^7 entries through aliases
  for (int level = 1; level < 8; ++level) {
    laughs += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " {";
    for (int k = 0; k < 10; ++k) {
      laughs += (k > 0 ? ", k" : "k") + std::to_string(k) + ": *l" + std::to_string(level - 1);
    }
    laughs += "}\n";
  }
  config.AddFinding("alias-expansion", laughs + "tracking: *l7\n");

  // The sequence reader's seeds: the selector byte (sequence_reader_fuzzer.cc: 0 rgb, 1 depth,
  // 2 mask, 3 cam_K.txt, 4 meta.yaml), then the file.
  Corpus sequence(out, "sequence_reader");
  cv::Mat rgb(4, 4, CV_8UC3), rgba(4, 4, CV_8UC4), grey(4, 4, CV_8UC1), depth(4, 4, CV_16UC1);
  cv::randu(rgb, 0, 256);
  cv::randu(rgba, 0, 256);
  cv::randu(grey, 0, 256);
  cv::randu(depth, 0, 65535);
  cv::Mat mask(4, 4, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 2, 4)) = 1;
  sequence.Add('\0' + Png(rgb));
  sequence.Add('\0' + Png(rgba));
  sequence.Add('\0' + Png(grey));
  sequence.Add('\1' + Png(depth));
  sequence.Add('\2' + Png(mask));
  sequence.Add('\2' + Png(rgb));
  sequence.Add(std::string("\3") + "500 0 1.5\n0 500 1.5\n0 0 1\n");
  sequence.Add("\4depth_scale: 0.0001\nfps: 15\nobject: cubesat\n");
  sequence.AddFinding("depth-scale-beyond-float", "\4depth_scale: 1e300\nfps: 30\n");
  sequence.AddFinding("png-header-claiming-30000x30000", '\0' + PngClaiming(rgb, 30000, 30000));
  sequence.AddFinding("depth-png-header-claiming-65535x65535",
                      '\1' + PngClaiming(depth, 65535, 65535));
  return 0;
}
