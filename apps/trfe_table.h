// Printing for `ncslam trfe`: the Table II-style score table, one prediction, and reading a
// cloud with normals from a PLY (point cloud with nx ny nz) or any mesh file (sampled).
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "ncslam/frontends/trfe/pca_frame.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/io/mesh.h"
#include "ncslam/training/trfe_scores.h"

namespace ncslam::apps {

struct TrfeTableRow {
  std::string method;
  std::string description;
  trfe::TrfeScores scores;
};

void PrintTrfeTable(std::ostream& out, const std::vector<TrfeTableRow>& rows);
// How visible each half turn (about body X, Y, Z) is on each shape the rows scored: the symmetry
// defect of eval/symmetry_defect.h of the procedural model of that name (below 0.7: a symmetry;
// 1-2: only a small part such as an aperture door tells the answer from its twin).
using HalfTurnDefects = std::map<std::string, std::array<double, 3>>;
HalfTurnDefects MeasureHalfTurnDefects(const std::vector<TrfeTableRow>& rows);

// Every row's per-cloud results as CSV (method, shape, category, correct_category, error_deg,
// line_error_deg, confidence, direction_confidence, x_reversed, y_reversed, z_reversed,
// half_turn_defect_x, _y, _z), for a spreadsheet. Throws std::runtime_error naming the file when
// it cannot be written, std::out_of_range for a shape missing from `defects`.
void WriteTrfeCloudCsv(const std::filesystem::path& path, const std::vector<TrfeTableRow>& rows,
                       const HalfTurnDefects& defects);
void PrintTrfePrediction(std::ostream& out, const std::string& source,
                         const trfe::TrfePrediction& prediction);
// For weights with a part head (prediction.centres not empty): per part the centres named it,
// their share and their mean position on the predicted axes, in radii of the cloud.
void PrintPredictedParts(std::ostream& out, const trfe::TrfePrediction& prediction);
// The prediction's centres as a point cloud coloured by the part the head names (body grey,
// solar_panel blue, aperture_door red, aperture orange, aft_end green, payload magenta, antenna
// cyan), for `trfe predict --parts-out`.
io::Mesh CentresByPart(const trfe::TrfePrediction& prediction);

// Throws std::runtime_error naming the file: missing, unreadable, or a point cloud without
// normals.
trfe::CloudMatrix6f ReadCloudWithNormals(const std::filesystem::path& path);

}  // namespace ncslam::apps
