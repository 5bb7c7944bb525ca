// Prediction records (co_sim/predictions.h, predictions.csv) and their decomposition (studies/diagnose.h):
// on the flow plant a plan predicts its next step exactly, and the parts of every error sum to the realised
// totals (docs/diagnostics.md).
#include "studies/diagnose.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/outputs.h"
#include "co_sim/predictions.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_link.h"
#include "tests/common/tiny_node.h"

namespace bagflow::studies {
namespace {

using co_sim::PredictionRow;

co_sim::RunResult RunText(const std::string& yaml, const std::string& controller, const std::string& dir) {
  const network::Scenario s = network::LoadScenarioFromString(yaml, "test.yaml");
  co_sim::RunRequest request;
  request.plant = "flow";
  request.controller = controller;
  request.out_dir = dir;
  request.plots = false;
  return co_sim::RunScenario(s, request, nullptr);
}

std::vector<PredictionRow> ReadPredictions(const std::string& dir) {
  const std::string path = dir + "/" + co_sim::kPredictionsFile;
  return co_sim::ParsePredictionsCsv(test::ReadFile(path), path);
}

// Σ predicted + Σ contributions = Σ realised per k and quantity, against sums taken from the rows directly.
void ExpectTotalsAddUp(const std::vector<PredictionRow>& rows, const Diagnosis& d) {
  std::map<std::pair<int, std::string>, std::pair<double, double>> direct;  // predicted, realised
  for (const PredictionRow& r : rows) {
    direct[{r.k, r.quantity}].first += r.predicted;
    direct[{r.k, r.quantity}].second += r.realised;
  }
  ASSERT_EQ(d.totals.size(), direct.size());
  std::map<std::pair<int, std::string>, double> by_source;  // Σ signed contributions
  for (const Contribution& c : d.contributions) by_source[{c.k, c.quantity}] += c.signed_error;
  for (const QuantityTotal& t : d.totals) {
    const auto [predicted, realised] = direct.at({t.k, t.quantity});
    const double scale = 1.0 + std::abs(realised) + std::abs(predicted);
    EXPECT_NEAR(t.predicted, predicted, 1e-9 * scale) << t.quantity;
    EXPECT_NEAR(t.realised, realised, 1e-9 * scale) << t.quantity;
    EXPECT_NEAR(predicted + t.contributions, realised, 1e-9 * scale) << t.k << " " << t.quantity;
    const double sourced = by_source[{t.k, t.quantity}];
    EXPECT_NEAR(predicted + sourced, realised, 1e-9 * scale) << t.k << " " << t.quantity;
  }
}

// The model is the plant: every k = 1 record is as planned, to the LP's tolerance. Returns the bags the k = 1
// records deliver.
double ExpectNextStepAsPlanned(const std::vector<PredictionRow>& rows) {
  double delivered = 0.0;
  for (const PredictionRow& row : rows) {
    if (row.k != 1) continue;
    EXPECT_NEAR(row.realised, row.predicted, 1e-6) << row.step << " " << row.quantity << " " << row.entity;
    if (row.quantity == "delivery") delivered += row.realised;
  }
  return delivered;
}

TEST(Predictions, NodeLpOnTheFlowPlantPredictsItsNextStepExactly) {
  const std::string dir = test::FreshTempDir();
  const co_sim::RunResult r = RunText(test::kTinyNode, "lp", dir);
  const std::vector<PredictionRow> rows = ReadPredictions(dir);
  ASSERT_FALSE(rows.empty());
  const int steps = 20;  // 10 s at Δt = 0.5 s, a control step each
  const int n = static_cast<int>(r.options.horizon.value());
  ASSERT_GT(n, 1);
  // Every step has its k = 1 record of each series; k = N for the steps whose target is inside the run.
  std::map<int, int> per_k;
  for (const PredictionRow& row : rows) {
    ++per_k[row.k];
    EXPECT_EQ(row.target_step, row.step + row.k - 1);
    EXPECT_DOUBLE_EQ(row.t_s, row.step * 0.5);
  }
  ASSERT_EQ(per_k.size(), 2u);
  const int series = per_k[1] / steps;
  EXPECT_EQ(per_k[1], series * steps);
  EXPECT_EQ(per_k[n], series * (steps - n + 1));
  const double delivered = ExpectNextStepAsPlanned(rows);
  // The k = 1 deliveries are every bag the run delivered.
  EXPECT_NEAR(delivered, r.kpi.bags_delivered, 1e-9);
  EXPECT_GT(delivered, 0.0);
  const auto has = [&](const std::string& q) {
    return std::any_of(rows.begin(), rows.end(), [&](const PredictionRow& x) { return x.quantity == q; });
  };
  for (const char* q : {"delivery", "release", "outflow", "occupancy"}) EXPECT_TRUE(has(q)) << q;
  ExpectTotalsAddUp(rows, Diagnose(rows));
}

TEST(Predictions, LinkMpcOnTheFlowPlantPredictsItsNextStepExactly) {
  const std::string dir = test::FreshTempDir();
  const co_sim::RunResult r = RunText(test::kTinyLink, "mpc", dir);
  const std::vector<PredictionRow> rows = ReadPredictions(dir);
  ASSERT_FALSE(rows.empty());
  const double delivered = ExpectNextStepAsPlanned(rows);
  EXPECT_NEAR(delivered, r.kpi.bags_delivered, 1e-9);
  EXPECT_NEAR(delivered, 10.0, 1e-4);  // every bag, to the LP's tolerance
  ExpectTotalsAddUp(rows, Diagnose(rows));
}

TEST(Predictions, VerticalLpOnTheFlowPlantPredictsItsNextStepExactly) {
  const std::string dir = test::FreshTempDir();
  const network::Scenario s =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch3-single-od.yaml");
  co_sim::RunRequest request;
  request.plant = "flow";
  request.controller = "vlp";
  request.out_dir = dir;
  request.plots = false;
  const co_sim::RunResult r = co_sim::RunScenario(s, request, nullptr);
  const std::vector<PredictionRow> rows = ReadPredictions(dir);
  ASSERT_FALSE(rows.empty());
  const double delivered = ExpectNextStepAsPlanned(rows);
  EXPECT_NEAR(delivered, r.kpi.bags_delivered, 1e-9);
  EXPECT_GT(delivered, 0.0);
  ExpectTotalsAddUp(rows, Diagnose(rows));
}

TEST(Predictions, HeuristicsRecordNone) {
  const std::string dir = test::FreshTempDir();
  RunText(test::kTinyNode, "static", dir);
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + co_sim::kPredictionsFile));
  try {
    DiagnoseRunDirectory(dir, dir, {}, "");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("predictions.csv"));
    EXPECT_THAT(e.what(), testing::HasSubstr("static"));
  }
}

PredictionRow Row(int step, int k, const std::string& quantity, const std::string& entity,
                  const std::string& destination, double predicted, double realised) {
  PredictionRow r;
  r.step = step;
  r.k = k;
  r.target_step = step + k - 1;
  r.quantity = quantity;
  r.source = (quantity == "release" || quantity == "delivery" ? "station:" : "track:") + entity;
  r.entity = entity;
  r.destination = destination;
  r.predicted = predicted;
  r.realised = realised;
  return r;
}

double Part(const Diagnosis& d, const std::string& source, const std::string& kind) {
  double sum = 0.0;
  for (const Contribution& c : d.contributions) {
    if (c.source == source && c.kind == kind) sum += c.abs_error;
  }
  return sum;
}

TEST(Diagnose, SplitsRateOrderTravelTimeAndCapacity) {
  std::vector<PredictionRow> rows = {
      // Order: a lane released 2 carts for A where 2 for B were planned — the right count.
      Row(0, 1, "release", "L", "A", 2.0, 0.0),
      Row(0, 1, "release", "L", "B", 0.0, 2.0),
      // Rate: a station released 1 cart where 3 were planned.
      Row(0, 1, "release", "M", "A", 3.0, 1.0),
      // Travel time: a cart delivered one step later than planned (window ±1 step).
      Row(5, 1, "delivery", "U", "U", 1.0, 0.0),
      Row(6, 1, "delivery", "U", "U", 0.0, 1.0),
      // Capacity: a track held 4 carts where 6 were planned.
      Row(0, 1, "occupancy", "T", "", 6.0, 4.0),
  };
  DiagnoseOptions options;
  options.window_steps = 1;
  const Diagnosis d = Diagnose(rows, options);
  EXPECT_NEAR(Part(d, "station:L", "order"), 4.0, 1e-12);  // |−2| + |+2|
  EXPECT_NEAR(Part(d, "station:L", "rate"), 0.0, 1e-12);
  EXPECT_NEAR(Part(d, "station:M", "rate"), 2.0, 1e-12);
  EXPECT_NEAR(Part(d, "station:M", "order"), 0.0, 1e-12);
  EXPECT_NEAR(Part(d, "station:U", "travel time"), 2.0, 1e-12);  // −1 then +1 around a mean of 0
  EXPECT_NEAR(Part(d, "station:U", "rate"), 0.0, 1e-12);
  EXPECT_NEAR(Part(d, "track:T", "capacity"), 2.0, 1e-12);
  ExpectTotalsAddUp(rows, d);
  // Ranked by |error|: the order error of L first.
  ASSERT_FALSE(d.contributions.empty());
  EXPECT_EQ(d.contributions[0].source, "station:L");
  EXPECT_EQ(d.contributions[0].kind, "order");
  EXPECT_THAT(DiagnosisCsv(d),
              testing::StartsWith("k,quantity,source,kind,records,abs_error,signed_error\n"));
}

TEST(Diagnose, UnknownQuantityIsRefused) {
  EXPECT_THROW(Diagnose({Row(0, 1, "teleports", "T", "", 1.0, 0.0)}), core::InputError);
}

// docs/outputs.md gives every header as the code writes it.
TEST(Diagnose, OutputsDocumentTheHeaders) {
  const std::string docs = test::ReadFile(std::string(BAGFLOW_SOURCE_DIR) + "/docs/outputs.md");
  const auto header = [](const std::string& text) { return text.substr(0, text.find('\n')); };
  const Diagnosis empty;
  for (const std::string& h : {header(co_sim::PredictionsCsv({}, {}, 1.0)), header(DiagnosisCsv(empty)),
                               header(DiagnosisTotalsCsv(empty)), header(DiagnosisTimeCsv(empty, 1.0))}) {
    EXPECT_THAT(docs, testing::HasSubstr("`" + h + "`"));
  }
  EXPECT_THAT(docs, testing::HasSubstr("## predictions.csv"));
  EXPECT_THAT(docs, testing::HasSubstr("## bagflow diagnose RUN_DIR"));
}

}  // namespace
}  // namespace bagflow::studies
