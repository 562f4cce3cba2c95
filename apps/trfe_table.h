// Printing for `ncslam trfe`: the Table II-style score table, one prediction, and reading a
// cloud with normals from a PLY (point cloud with nx ny nz) or any mesh file (sampled).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "ncslam/frontends/trfe/pca_frame.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/training/trfe_scores.h"

namespace ncslam::apps {

struct TrfeTableRow {
  std::string method;
  std::string description;
  trfe::TrfeScores scores;
};

void PrintTrfeTable(std::ostream& out, const std::vector<TrfeTableRow>& rows);
// Every row's per-cloud results as CSV (method, shape, category, correct_category, error_deg,
// line_error_deg, confidence, direction_confidence), for a spreadsheet. Throws
// std::runtime_error naming the file when it cannot be written.
void WriteTrfeCloudCsv(const std::filesystem::path& path, const std::vector<TrfeTableRow>& rows);
void PrintTrfePrediction(std::ostream& out, const std::string& source,
                         const trfe::TrfePrediction& prediction);

// Throws std::runtime_error naming the file: missing, unreadable, or a point cloud without
// normals.
trfe::CloudMatrix6f ReadCloudWithNormals(const std::filesystem::path& path);

}  // namespace ncslam::apps
