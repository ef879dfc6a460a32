// mrqp sweep: the plan (grid combinations, random draws, shards) and real sweeps of the
// stand scenario, whole and in shards merged, giving the same table.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>

#include "mrqp/error.hpp"
#include "mrqp/run/report.hpp"
#include "mrqp/run/sweep.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

TEST(SweepPlan, GridsCombineAndDrawsAreReproducible) {
  SweepSpec spec;
  spec.grids = {"objects.box.mass=0.35,3,8", "sim.backend=bullet,ode"};
  spec.ranges = {"sim.ground_friction=0.5:1.0"};
  spec.random = 2;
  spec.seed = 7;
  const SweepPlan plan = planSweep(spec);
  EXPECT_EQ(plan.keys,
            (std::vector<std::string>{"objects.box.mass", "sim.backend", "sim.ground_friction"}));
  ASSERT_EQ(plan.runs.size(), 12u);  // 3 x 2 combinations x 2 draws
  std::set<std::pair<std::string, std::string>> combos;
  for (const SweepRun& r : plan.runs) {
    ASSERT_EQ(r.values.size(), 3u);
    combos.emplace(r.values[0].second, r.values[1].second);
    const double mu = std::stod(r.values[2].second);
    EXPECT_GE(mu, 0.5);
    EXPECT_LE(mu, 1.0);
  }
  EXPECT_EQ(combos.size(), 6u);
  // The same seed, the same draws.
  const SweepPlan again = planSweep(spec);
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    EXPECT_EQ(again.runs[i].values, plan.runs[i].values);
}

TEST(SweepPlan, ShardsAreDisjointAndTheirUnionIsTheSweep) {
  SweepSpec spec;
  spec.grids = {"a=1,2,3,4,5,6,7"};
  const SweepPlan plan = planSweep(spec);
  std::multiset<int> seen;
  for (int k = 0; k < 3; ++k)
    for (const SweepRun& r : shardOf(plan.runs, k, 3)) seen.insert(r.index);
  EXPECT_EQ(seen.size(), plan.runs.size());
  for (const SweepRun& r : plan.runs) EXPECT_EQ(seen.count(r.index), 1u);
}

TEST(SweepPlan, BadSpecsAreNamed) {
  auto error = [](SweepSpec s) {
    try {
      planSweep(s);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error({.grids = {"mass"}}), ::testing::HasSubstr("--grid 'mass': expected KEY="));
  EXPECT_THAT(error({.ranges = {"mu=1:0"}, .random = 3}), ::testing::HasSubstr("LO is above HI"));
  EXPECT_THAT(error({.ranges = {"mu=0:1"}}), ::testing::HasSubstr("--random"));
  EXPECT_THAT(error({.grids = {"a=1,2"}, .ranges = {"a=0:1"}, .random = 1}),
              ::testing::HasSubstr("swept twice"));
  EXPECT_THROW(parseShard("3/3"), Error);
  EXPECT_THROW(parseShard("1/0"), Error);
  EXPECT_EQ(parseShard("2/5"), (std::pair<int, int>{2, 5}));
}

// A real sweep: 4 runs of the stand scenario, whole and as 2 shards then merged.
TEST(SweepCommand, ShardsMergedGiveTheWholeSweepsTable) {
  const fs::path tmp = fs::temp_directory_path() / "mrqp_sweep_test";
  fs::remove_all(tmp);
  const std::string common = std::string(MRQP_BIN) + " sweep " + MRQP_SOURCE_DIR +
                             "/configs/stand.yaml --quiet --set duration=0.2 --set "
                             "'snapshots={times: []}' --grid sim.backend=bullet,ode --random 2 "
                             "--seed 3 --range sim.ground_friction=0.6:1.0 ";
  ASSERT_EQ(std::system((common + "-j 2 --out " + (tmp / "whole").string()).c_str()), 0);
  for (const char* shard : {"0/2", "1/2"})
    ASSERT_EQ(
        std::system((common + "--shard " + shard + " --out " + (tmp / "shards").string()).c_str()),
        0);
  ASSERT_EQ(std::system((common + "--merge --out " + (tmp / "shards").string()).c_str()), 0);
  const auto whole = readCsv(tmp / "whole" / "sweep.csv");
  const auto merged = readCsv(tmp / "shards" / "sweep.csv");
  ASSERT_EQ(whole.size(), 5u);  // header + 4 runs
  ASSERT_EQ(merged.size(), whole.size());
  const auto& header = whole.front();
  const auto wall = std::find(header.begin(), header.end(), "wall_time_s") - header.begin();
  for (std::size_t r = 0; r < whole.size(); ++r)
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (static_cast<long>(c) == wall) continue;
      EXPECT_EQ(merged[r][c], whole[r][c]) << r << " " << header[c];
    }
  const auto outcome = std::find(header.begin(), header.end(), "outcome") - header.begin();
  for (std::size_t r = 1; r < whole.size(); ++r) EXPECT_EQ(whole[r][outcome], "success") << r;
  // Both reports: the success map over the two swept keys, each run's report linked.
  for (const char* dir : {"whole", "shards"}) {
    SCOPED_TRACE(dir);
    std::ifstream in(tmp / dir / "report.html");
    const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THAT(html, ::testing::HasSubstr("4 of 4 runs succeeded"));
    EXPECT_THAT(html, ::testing::HasSubstr("<table id=\"success-map\"><tr><th>sim.backend \\ "
                                           "sim.ground_friction</th>"));
    for (int i = 0; i < 4; ++i) {
      const std::string run = "runs/000" + std::to_string(i) + "/report.html";
      EXPECT_THAT(html, ::testing::HasSubstr("<a href=\"" + run + "\">"));
      EXPECT_TRUE(fs::exists(tmp / dir / run)) << run;
    }
  }
  fs::remove_all(tmp);
}

// Issue 17's perturbed box lift, 12 draws (docs/sweeps.md gives the 60-run command): every
// failure is a clean stop with its reason, never a fall. On 4833e81: 4 of 12 succeed, 7 stop
// at a set-down approach that does not converge (the box tilted in the hands), 1 at a QP
// failure after the set-down; with the contact ramps off one of those is a fall at 21 s.
TEST(SweepCommand, ThePerturbedBoxLiftNeverFalls) {
  const fs::path tmp = fs::temp_directory_path() / "mrqp_sweep_box_lift";
  fs::remove_all(tmp);
  const std::string cmd =
      std::string(MRQP_BIN) + " sweep " + MRQP_SOURCE_DIR +
      "/configs/box_lift.yaml --quiet --set 'snapshots={times: []}' --random 12 --seed 1 "
      "--range objects.box.mass=0.35:10 --range 'objects.box.position[0]=0.38:0.46' "
      "--range 'objects.box.position[1]=-0.04:0.04' --range objects.table.height=0.626:0.686 "
      "--range sim.ground_friction=0.5:1.0 --range demonstration.speed=0.8:1.25 -j 2 --out " +
      tmp.string();
  // The sweep exits non-zero when a run failed: what matters is the table.
  (void)std::system(cmd.c_str());
  const auto rows = readCsv(tmp / "sweep.csv");
  ASSERT_EQ(rows.size(), 13u);
  const auto& header = rows.front();
  const auto col = [&](const char* name) {
    return std::find(header.begin(), header.end(), name) - header.begin();
  };
  const auto outcome = col("outcome"), reason = col("reason");
  int successes = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r][outcome] == "success") {
      ++successes;
      continue;
    }
    EXPECT_EQ(rows[r][outcome], "failure") << r;
    EXPECT_FALSE(rows[r][reason].empty()) << r;
    EXPECT_THAT(rows[r][reason], ::testing::Not(::testing::HasSubstr("fell at"))) << r;
  }
  std::cout << successes << " of 12 perturbed box lifts succeeded\n";
  EXPECT_GE(successes, 4);
  fs::remove_all(tmp);
}

// The success map's cells: all, some or none of a cell's runs succeeded, or none ended.
TEST(SweepReport, CellsSayHowManyRunsSucceeded) {
  const fs::path dir = fs::temp_directory_path() / "mrqp_sweep_report_test";
  fs::create_directories(dir);
  SweepReport r;
  r.config = "box_lift.yaml";
  r.keys = {"objects.box.mass"};
  const auto row = [](int i, const char* mass, const char* outcome) {
    return SweepRow{SweepRun{i, {{"objects.box.mass", mass}}}, outcome, "why", {}};
  };
  r.rows = {row(0, "0.35", "success"), row(1, "0.35", "success"), row(2, "3", "success"),
            row(3, "3", "failure"),    row(4, "8", "failure"),    row(5, "12", "error")};
  writeSweepReport(dir / "report.html", r);
  std::ifstream in(dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(html, ::testing::HasSubstr("3 of 6 runs succeeded"));
  EXPECT_THAT(html, ::testing::HasSubstr("<tr><th>0.35</th><td class=\"cell-ok\">2 / 2</td></tr>"));
  EXPECT_THAT(html, ::testing::HasSubstr("<tr><th>3</th><td class=\"cell-mixed\">1 / 2</td></tr>"));
  EXPECT_THAT(html, ::testing::HasSubstr("<tr><th>8</th><td class=\"cell-fail\">0 / 1</td></tr>"));
  EXPECT_THAT(html,
              ::testing::HasSubstr("<tr><th>12</th><td class=\"cell-error\">0 / 1</td></tr>"));
  // No run folder holds a report: the runs are named, not linked.
  EXPECT_EQ(html.find("<a href="), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mrqp
