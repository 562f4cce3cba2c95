#include "ncslam/pipeline/recon_report.h"

#include <algorithm>

namespace ncslam {

void WriteReconYaml(std::ostream& out, const std::optional<recon::ReconSummary>& summary,
                    int model_vertices, int model_triangles, const std::string& note) {
  out << "reconstruction:  # docs/RECONSTRUCTION.md\n";
  if (!summary) {
    out << "  ran: false\n  note: \"" << note << "\"\n";
    return;
  }
  const recon::ReconSummary& s = *summary;
  out << "  ran: true\n";
  out << "  model: " << (model_triangles > 0 ? "model.ply" : "none") << "  # " << model_vertices
      << " vertices, " << model_triangles << " triangles\n";
  if (!note.empty()) out << "  note: \"" << note << "\"\n";
  out << "  voxel_size_m: " << s.voxel_size << "\n  truncation_m: " << s.truncation << "\n";
  out << "  refined_keyframes: " << s.refined_keyframes
      << "  # written back to the keyframe graph and fixed\n";
  out << "  rejected_updates: " << s.rejected_updates << "\n";
  out << "  peak_field_mb: " << s.peak_field_bytes / 1e6 << "\n";
  out << "  peak_images_mb: " << s.peak_image_bytes / 1e6 << "\n";
  out << "  retired_images: " << s.retired_images
      << "  # fused into the base field and dropped (recon.held_images)\n";
  out << "  peak_base_field_mb: " << s.peak_base_field_bytes / 1e6 << "\n";
  double longest = 0.0;
  for (const recon::RoundStats& r : s.rounds) longest = std::max(longest, r.total_s);
  out << "  rounds: " << s.rounds.size() << "\n  longest_round_s: " << longest << "\n";
  out << "  per_round:  # keyframes (free), field vertices, solve vertices, pixel samples (all, in "
         "the field), residuals, "
         "seconds per stage, largest keyframe move (m)\n";
  for (const recon::RoundStats& r : s.rounds) {
    out << "    - {round: " << r.round << ", keyframes: " << r.keyframes
        << ", free: " << r.free_keyframes << ", vertices: " << r.vertices
        << ", solve_vertices: " << r.free_vertices << ", samples: [" << r.samples << ", "
        << r.samples_in_field << "], residuals: " << r.residuals << ", fusion_s: " << r.fusion_s
        << ", build_s: " << r.build_s << ", solve_s: " << r.solve_s;
    if (r.coarse_s > 0.0) out << ", coarse_s: " << r.coarse_s;  // recon.coarse_passes only
    out << ", total_s: " << r.total_s << ", iterations: " << r.iterations << ", cost: ["
        << r.initial_cost << ", " << r.final_cost << "], termination: " << r.termination
        << ", max_pose_update_m: " << r.max_pose_update_m << "}\n";
  }
}

}  // namespace ncslam
