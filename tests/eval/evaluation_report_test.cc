#include "ncslam/eval/evaluation_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/file_test_util.h"

namespace ncslam::eval {
namespace {

using test::Contains;

RunEvaluation Example() {
  RunEvaluation evaluation;
  evaluation.options.sequence_dir = "/data/seq";
  evaluation.options.run_dir = "/runs/a";
  KpecResult& kpec = evaluation.kpec;
  kpec.alignment = Alignment::kFirstFrame;
  kpec.reference_frame = 0;
  kpec.frames.resize(9);
  kpec.missing_frames = {4, 8};
  kpec.num_ignored_estimates = 1;
  kpec.e_t = 0.0125;
  kpec.e_r = 2.0 * M_PI / 180.0;
  kpec.e_p = kpec.e_t + kpec.e_r;
  return evaluation;
}

// Scores that are not numbers (a ground-truth translation of zero makes E_T infinite) are null
// in the JSON, which stays valid, never "nan".
TEST(EvaluationReportTest, JsonStaysValidWhenAScoreIsNotANumber) {
  RunEvaluation evaluation = Example();
  evaluation.kpec.e_t = std::numeric_limits<double>::infinity();
  evaluation.kpec.e_p = std::nan("");
  const std::string json = FormatEvaluationJson(evaluation);
  EXPECT_TRUE(Contains(json, "\"E_T\": null")) << json;
  EXPECT_TRUE(Contains(json, "\"E_P\": null")) << json;
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
}

TEST(EvaluationReportTest, TableIsLabelled) {
  RunEvaluation evaluation = Example();
  std::string table = FormatEvaluationTable(evaluation);
  EXPECT_TRUE(Contains(table, "alignment       first-frame"));
  EXPECT_TRUE(Contains(table, "frames scored   9 of 11 ground-truth frames"));
  EXPECT_TRUE(Contains(table, "frames missing  2: 4, 8"));
  EXPECT_TRUE(Contains(table, "ignored         1 estimates"));
  EXPECT_TRUE(Contains(table, "E_T             0.012500"));
  EXPECT_TRUE(Contains(table, "E_R             2.0000 deg"));
  EXPECT_TRUE(Contains(table, "E_P             0.047407"));
  EXPECT_FALSE(Contains(table, "chamfer"));

  evaluation.chamfer = ChamferResult();
  evaluation.chamfer->chamfer = 0.00603;
  evaluation.chamfer->relative = 0.0012;
  evaluation.kpec.alignment = Alignment::kTrf;
  table = FormatEvaluationTable(evaluation);
  EXPECT_TRUE(Contains(table, "alignment       trf"));
  EXPECT_TRUE(Contains(table, "chamfer         0.6030 cm    0.00120 of the true model"));
  // A three-digit angle keeps a space before its description.
  evaluation.kpec.e_r = 178.6267 * M_PI / 180.0;
  EXPECT_TRUE(Contains(FormatEvaluationTable(evaluation), "178.6267 deg mean rotation error"));
}

TEST(EvaluationReportTest, LongMissingListsAreShortened) {
  RunEvaluation evaluation = Example();
  evaluation.kpec.missing_frames.clear();
  for (int k = 100; k < 130; ++k) evaluation.kpec.missing_frames.push_back(k);
  EXPECT_TRUE(Contains(FormatEvaluationTable(evaluation), "119, ... (10 more)"));
  EXPECT_TRUE(Contains(FormatEvaluationJson(evaluation), "128, 129]"));
}

TEST(EvaluationReportTest, JsonHasTheDocumentedKeys) {
  RunEvaluation evaluation = Example();
  std::string json = FormatEvaluationJson(evaluation);
  EXPECT_EQ(json,
            "{\"align\": \"first-frame\", \"E_T\": 0.0125, \"E_R_deg\": 2, \"E_P\": "
            "0.047406585039886595, \"frames\": 9, \"missing\": 2, \"missing_frames\": [4, 8], "
            "\"ignored_estimates\": 1, \"reference_frame\": 0}\n");
  evaluation.chamfer = ChamferResult();
  evaluation.chamfer->chamfer = 0.00603;
  evaluation.chamfer->relative = 0.0012;
  evaluation.chamfer->reference_samples.effective_spacing = 0.005;
  evaluation.chamfer->mean_estimate_to_reference = 0.002;
  evaluation.chamfer->mean_reference_to_estimate = 0.01006;
  json = FormatEvaluationJson(evaluation);
  EXPECT_TRUE(Contains(json, "\"chamfer_cm\": 0.603, \"chamfer_rel\": 0.0012"));
  EXPECT_TRUE(Contains(json,
                       "\"chamfer_spacing_mm\": 5, \"accuracy_cm\": 0.2, "
                       "\"completeness_cm\": 1.006}"));
}

TEST(EvaluationReportTest, ListsEveryTrfePrediction) {
  RunEvaluation evaluation = Example();
  evaluation.kpec.alignment = Alignment::kTrf;
  TrfPredictionScore first;
  first.after_frame = 40;
  first.trigger = "coverage";
  first.category = "nosym";
  first.weight = 0.72;
  first.e_r = M_PI;
  TrfPredictionScore last = first;
  last.after_frame = 299;
  last.trigger = "model \"mesh\"";  // quotes stay valid JSON
  last.weight = 4;
  last.supports = true;
  last.e_r = 1.5 * M_PI / 180;
  evaluation.trf_predictions = {first, last};
  const std::string table = FormatEvaluationTable(evaluation);
  EXPECT_TRUE(Contains(table, "TRFE predictions, each scored as if the run had kept its frame"))
      << table;
  EXPECT_TRUE(Contains(table,
                       "after frame 40    coverage         nosym    weight 0.720      "
                       "180.00 deg\n"))
      << table;
  EXPECT_TRUE(Contains(table, "1.50 deg  (supports the fused frame)")) << table;
  const std::string json = FormatEvaluationJson(evaluation);
  EXPECT_TRUE(Contains(json,
                       ", \"trf_predictions\": [{\"after_frame\": 40, \"trigger\": \"coverage\", "
                       "\"category\": \"nosym\", \"weight\": 0.72, \"supports\": false, "
                       "\"E_R_deg\": 180}, {\"after_frame\": 299, \"trigger\": "
                       "\"model \\\"mesh\\\"\", "))
      << json;
  EXPECT_TRUE(Contains(json, "\"supports\": true, \"E_R_deg\": 1.5}]}\n")) << json;
}

TEST(EvaluationReportTest, WarnsWhenTheSampleCapWasReached) {
  RunEvaluation evaluation = Example();
  EXPECT_TRUE(EvaluationWarnings(evaluation).empty());
  evaluation.options.gt_mesh = "hubble.glb";
  evaluation.options.est_mesh = "model.ply";
  evaluation.chamfer = ChamferResult();
  EXPECT_TRUE(EvaluationWarnings(evaluation).empty());
  evaluation.chamfer->reference_samples.capped = true;
  evaluation.chamfer->reference_samples.area = 4000.0;
  evaluation.chamfer->reference_samples.effective_spacing = 0.0365;
  const std::vector<std::string> warnings = EvaluationWarnings(evaluation);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0], "hubble.glb"));
  EXPECT_TRUE(Contains(warnings[0], "sampled at 36.50 mm"));
}

}  // namespace
}  // namespace ncslam::eval
