// Design maps beyond one machine (issue #16, part 3): the slicing rule, shards merged into the
// files one run writes, bad parts refused naming the file, the CLI's --shard, merge and
// --emit-slurm with their bad input, and (label `cluster`, SlurmCluster.*) a 3-shard map run
// on the one-node Slurm cluster scripts/slurm-localhost starts, against the single run.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "io/atomic_file.hpp"
#include "run/design_map.hpp"
#include "run/map_shard.hpp"
#include "run/prepared_study.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

/// Every "wall_time_s" in the tree set to 0: the one figure that differs between two runs of
/// the same solves.
json withoutWallTimes(json j) {
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) v = k == "wall_time_s" ? json(0) : withoutWallTimes(v);
  } else if (j.is_array()) {
    for (json& v : j) v = withoutWallTimes(v);
  }
  return j;
}

/// A CSV text's lines, its wall_time_s column blanked.
std::vector<std::string> csvWithoutWallTimes(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  std::string line;
  int column = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    if (column < 0) {
      column =
          static_cast<int>(std::find(cells.begin(), cells.end(), "wall_time_s") - cells.begin());
    } else if (column < static_cast<int>(cells.size())) {
      cells[static_cast<size_t>(column)] = "";
    }
    std::string joined;
    for (size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    lines.push_back(joined);
  }
  return lines;
}

std::map<std::string, std::string> byName(
    const std::vector<std::pair<std::string, std::string>>& files) {
  return {files.begin(), files.end()};
}

/// Writes a map's files into `dir` (as the CLI does: atomically, one group).
void writeMap(const fs::path& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  fs::create_directories(dir);
  std::vector<std::pair<std::string, std::string>> paths;
  for (const auto& [name, text] : files) paths.push_back({(dir / name).string(), text});
  writeFilesAtomically(paths);
}

class MapShardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gaitstudio-shard-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(MapShard, TheSlicesPartitionTheGridInContiguousBlocksAndBadOnesAreRefused) {
  for (int points : {1, 2, 5, 9, 10, 37, 100, 10000}) {
    for (int count : {1, 2, 3, 4, 7, 9, 10, 64, 10000}) {
      if (count > points) {
        EXPECT_NE(refusal([&] {
                    (void)shardPoints(points, {0, count});
                  }).find("so at most " + std::to_string(points) + " shard"),
                  std::string::npos)
            << points << " points, " << count << " shards";
        continue;
      }
      int next = 0, smallest = points, largest = 0;
      for (int k = 0; k < count; ++k) {
        const auto [first, end] = shardPoints(points, {k, count});
        EXPECT_EQ(first, next) << "shard " << k << "/" << count << " of " << points;
        next = end;
        smallest = std::min(smallest, end - first);
        largest = std::max(largest, end - first);
      }
      EXPECT_EQ(next, points) << count << " shards of " << points << " points";
      EXPECT_GE(smallest, 1) << "no empty shard";
      EXPECT_LE(largest - smallest, 1) << "shards differ by at most one point";
    }
  }
  EXPECT_EQ(shardPoints(9, {1, 3}), (std::pair<int, int>{3, 6}));
  EXPECT_EQ(shardPoints(10, {0, 3}), (std::pair<int, int>{0, 3}));
  EXPECT_EQ(shardPoints(10, {2, 3}), (std::pair<int, int>{6, 10}));
  EXPECT_NE(refusal([] {
              (void)shardPoints(9, {3, 3});
            }).find("--shard 3/3: K must be 0 to 2"),
            std::string::npos);
  EXPECT_NE(refusal([] {
              (void)shardPoints(9, {0, 0});
            }).find("--shard 0/0: N must be at least 1"),
            std::string::npos);

  const MapShard s = parseMapShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  // (A pair, not a structured binding: clang 14 cannot capture a binding in the lambdas.)
  for (const std::pair<std::string, std::string>& bad :
       std::vector<std::pair<std::string, std::string>>{
           {"", "expected K/N"},
           {"3", "expected K/N"},
           {"1-3", "expected K/N"},
           {"a/3", "expected K/N"},
           {"-1/3", "expected K/N"},
           {"1/3/4", "expected K/N"},
           {"1/", "expected K/N"},
           {"9999999/3", "expected K/N"},
           {"3/3", "--shard '3/3': K must be 0 to 2 (shards are numbered from 0)"},
           {"0/0", "--shard '0/0': N must be at least 1"},
       }) {
    const std::string msg = refusal([&] { (void)parseMapShard(bad.first); });
    EXPECT_NE(msg.find(bad.second), std::string::npos) << "'" << bad.first << "': " << msg;
  }
  // The grid neighbours the merge reports across borders: one step along one axis.
  EXPECT_EQ(mapNeighbours(3, 2, 0), (std::vector<int>{1, 3}));
  EXPECT_EQ(mapNeighbours(3, 2, 4), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(mapNeighbours(5, 1, 4), (std::vector<int>{3}));
}

// One shard is the whole map: its merge is the single run's files, byte for byte but for the
// wall times and the merge block. Three shards: the same at every point the merge does not
// report; the reported points are the border points of the slicing rule.
TEST_F(MapShardTest, MergedShardsAreTheSingleRunWhereverTheMergeDoesNotReportAPoint) {
  const auto p = PreparedStudy::loadFile(paperStudyPath());
  MapSettings ms;
  ms.axes = {parseMapAxis("timing.step_duration_s=0.4:0.8:0.05")};
  ms.jobs = 1;
  const MapResult whole = runDesignMap(*p, ms);
  ASSERT_EQ(whole.points.size(), 9u);
  auto single = byName(mapFiles(*p, whole, paperStudyPath(), 1, true));
  EXPECT_EQ(json::parse(single["map.json"]).count("shard"), 0u) << "a whole map has no shard block";
  const json single_json = withoutWallTimes(json::parse(single["map.json"]));

  for (int count : {1, 3}) {
    SCOPED_TRACE(std::to_string(count) + " shards");
    std::vector<std::string> dirs;
    int solves = 0, rounds = 0;
    for (int k = count - 1; k >= 0; --k) {  // any order
      ms.shard = MapShard{k, count};
      const MapResult part = runDesignMap(*p, ms);
      solves += part.solves;
      rounds = std::max(rounds, part.rounds);
      const fs::path d = dir_ / std::to_string(count) / ("shard-" + std::to_string(k));
      writeMap(d, mapFiles(*p, part, paperStudyPath(), 1, true));
      dirs.push_back(d.string());
      const json pj = json::parse(slurp(d / "map.json"));
      EXPECT_EQ(pj["shard"]["index"], k);
      EXPECT_EQ(pj["shard"]["count"], count);
      EXPECT_EQ(pj["shard"]["grid_points"], 9);
      EXPECT_EQ(pj["axes"], json::parse(single["map.json"])["axes"]) << "the full grid's axes";
      EXPECT_EQ(pj["points"].size(), pj["shard"]["points"].size());
    }
    const MergedMap m = mergeMapParts(dirs);
    EXPECT_EQ(m.shards, count);
    EXPECT_EQ(m.points, 9);
    auto merged = byName(m.files);
    ASSERT_TRUE(merged.count("map.json") && merged.count("map.csv"));
    for (int k = 0; k < 9; ++k) {
      const std::string name = "result-" + std::to_string(k) + ".json";
      ASSERT_TRUE(merged.count(name)) << name;
      if (std::find(m.cross_shard_points.begin(), m.cross_shard_points.end(), k) ==
          m.cross_shard_points.end()) {
        EXPECT_EQ(withoutWallTimes(json::parse(merged[name])),
                  withoutWallTimes(json::parse(single[name])))
            << name;
      }
    }
    json mj = json::parse(merged["map.json"]);
    ASSERT_TRUE(mj.contains("merge"));
    EXPECT_EQ(mj["merge"]["shards"], count);
    EXPECT_EQ(mj["merge"]["parts"].size(), static_cast<size_t>(count));
    EXPECT_EQ(mj["solves"], solves) << "the parts' solves, summed";
    EXPECT_EQ(mj["rounds"], rounds) << "the parts' largest round count";
    const json report = mj["merge"]["cross_shard_points"];
    mj.erase("merge");
    mj = withoutWallTimes(mj);
    const std::vector<std::string> single_csv = csvWithoutWallTimes(single["map.csv"]);
    const std::vector<std::string> merged_csv = csvWithoutWallTimes(merged["map.csv"]);
    ASSERT_EQ(merged_csv.size(), single_csv.size());
    EXPECT_EQ(merged_csv[0], single_csv[0]) << "the header";
    if (count == 1) {
      EXPECT_TRUE(m.cross_shard_points.empty());
      EXPECT_EQ(mj.dump(1), single_json.dump(1)) << "one shard: the single run's map.json";
      EXPECT_EQ(merged_csv, single_csv) << "one shard: the single run's map.csv";
      continue;
    }
    // 9 points in 3 shards: 0-2, 3-5, 6-8; points 2, 3, 5 and 6 have a neighbour across.
    EXPECT_EQ(m.cross_shard_points, (std::vector<int>{2, 3, 5, 6}));
    ASSERT_EQ(report.size(), 4u);
    EXPECT_EQ(report[0], (json{{"point", 2}, {"neighbours_in_other_shards", {3}}}));
    EXPECT_EQ(report[3], (json{{"point", 6}, {"neighbours_in_other_shards", {5}}}));
    // Everything but the points and the totals is the single run's.
    for (const char* key : {"format", "version", "study", "base_study", "joints", "axes"})
      EXPECT_EQ(mj[key], single_json[key]) << key;
    EXPECT_EQ(mj.count("shard"), 0u);
    ASSERT_EQ(mj["points"].size(), 9u);
    for (int k = 0; k < 9; ++k) {
      SCOPED_TRACE("point " + std::to_string(k));
      const json& a = mj["points"][static_cast<size_t>(k)];
      const json& b = single_json["points"][static_cast<size_t>(k)];
      EXPECT_EQ(a["index"], b["index"]);
      EXPECT_EQ(a["values"], b["values"]);
      const bool reported = std::find(m.cross_shard_points.begin(), m.cross_shard_points.end(),
                                      k) != m.cross_shard_points.end();
      if (!reported) {
        EXPECT_EQ(a, b) << "a point the merge does not report is the single run's";
        EXPECT_EQ(merged_csv[static_cast<size_t>(k) + 1], single_csv[static_cast<size_t>(k) + 1]);
      } else {
        // A reported point is solved from its own start and its own shard's neighbours: a
        // solve, whatever its J.
        EXPECT_EQ(a["status"].get<std::string>() == "not posed",
                  b["status"].get<std::string>() == "not posed");
        EXPECT_TRUE(a.contains("solution")) << a.dump();
      }
    }
  }
}

TEST_F(MapShardTest, BadPartsAreRefusedInOneLineNamingTheFile) {
  const auto p = PreparedStudy::loadFile(paperStudyPath());
  MapSettings ms;
  ms.axes = {parseMapAxis("contact.sole_length_m=0.16:0.2:0.02")};
  ms.jobs = 1;
  ms.max_rounds = 1;
  std::vector<std::string> good;
  for (int k = 0; k < 3; ++k) {
    ms.shard = MapShard{k, 3};
    const fs::path d = dir_ / ("shard-" + std::to_string(k));
    writeMap(d, mapFiles(*p, runDesignMap(*p, ms), paperStudyPath(), 1, false));
    good.push_back(d.string());
  }
  ASSERT_NO_THROW((void)mergeMapParts(good));
  // A copy of shard 1 with its map.json changed by `edit`.
  int copies = 0;
  auto tampered = [&](const std::function<void(json&)>& edit) {
    const fs::path d = dir_ / ("bad-" + std::to_string(copies++));
    fs::create_directories(d);
    fs::copy_file(fs::path(good[1]) / "map.csv", d / "map.csv");
    json j = json::parse(slurp(fs::path(good[1]) / "map.json"));
    edit(j);
    spit(d / "map.json", j.dump(1));
    return d.string();
  };
  const std::string g0 = good[0], g1 = good[1], g2 = good[2];
  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  const fs::path not_json = dir_ / "not-json";
  fs::create_directories(not_json);
  spit(not_json / "map.json", "{\"format\": ");
  const fs::path short_csv = dir_ / "short-csv";
  fs::create_directories(short_csv);
  fs::copy_file(fs::path(g1) / "map.json", short_csv / "map.json");
  spit(short_csv / "map.csv",
       slurp(fs::path(g1) / "map.csv").substr(0, slurp(fs::path(g1) / "map.csv").find('\n') + 1));
  const fs::path whole = dir_ / "whole";
  {
    MapSettings w = ms;
    w.shard.reset();
    writeMap(whole, mapFiles(*p, runDesignMap(*p, w), paperStudyPath(), 1, false));
  }
  struct Bad {
    std::vector<std::string> dirs;
    std::string expect;
  };
  const std::string other_study =
      tampered([](json& j) { j["base_study"]["contact"]["friction_coefficient"] = 0.5; });
  const std::string other_axes = tampered([](json& j) { j["axes"][0]["values"][2] = 0.21; });
  const std::string version2 = tampered([](json& j) { j["version"] = 2; });
  const std::string other_count = tampered([](json& j) { j["shard"]["count"] = 2; });
  const std::string other_points = tampered([](json& j) { j["shard"]["points"] = {2}; });
  const std::string other_rounds = tampered([](json& j) { j["shard"]["max_rounds"] = 0; });
  const std::string not_a_map = tampered([](json& j) { j["format"] = "gaitstudio.sweep"; });
  for (const Bad& b : {
           Bad{{}, "no part folders given"},
           Bad{{empty.string()},
               empty.string() + ": no map.json (not a part that map --shard K/N wrote)"},
           Bad{{(dir_ / "nowhere").string()}, (dir_ / "nowhere").string() + ": not a folder"},
           Bad{{not_json.string()}, (not_json / "map.json").string() + ": not JSON"},
           Bad{{whole.string()},
               (whole / "map.json").string() +
                   ": a whole map, not a part (written without --shard)"},
           Bad{{g0, g1, g2, g1},
               (fs::path(g1) / "map.json").string() + ": shard 1/3 again (" +
                   (fs::path(g1) / "map.json").string() + " is that shard too)"},
           Bad{{g0, g2}, "no part for shard 1/3 among the 2 folders given (parts: 0/3, 2/3)"},
           Bad{{g0, other_study, g2},
               other_study + "/map.json: another base study ($.base_study) than " + g0 +
                   "/map.json"},
           Bad{{g0, other_axes, g2}, other_axes + "/map.json: other axes"},
           Bad{{g0, version2, g2},
               version2 + "/map.json: map file version 2; this merge reads version 1"},
           Bad{{g0, other_count, g2}, other_count + "/map.json: shard 1/2: another shard count"},
           Bad{{g0, other_points, g2},
               other_points + "/map.json: shard 1/3 should hold points 1 to 1 of the 3"},
           Bad{{g0, other_rounds, g2}, other_rounds + "/map.json: another max_rounds"},
           Bad{{g0, not_a_map, g2}, not_a_map + "/map.json: not a map file"},
           Bad{{g0, short_csv.string(), g2},
               (short_csv / "map.csv").string() + ": 0 rows, but map.json has 1 points"},
       }) {
    const std::string msg = refusal([&] { (void)mergeMapParts(b.dirs); });
    EXPECT_NE(msg.find(b.expect), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

class CliMapShard : public CliTest {};

TEST_F(CliMapShard, ShardsAndTheirMergeAreTheMapAndBadInputExitsTwoWithNothingWritten) {
  const std::string study = quoted(paperStudyPath());
  const std::string map =
      "map --study " + study + " --vary contact.sole_length_m=0.16:0.2:0.02 --jobs 1 --quiet";
  CliRun r = run(map + " --out single");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (int k = 0; k < 3; ++k) {
    r = run(map + " --shard " + std::to_string(k) + "/3 --out p" + std::to_string(k));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("1 of 1 points feasible in shard " + std::to_string(k) + "/3"),
              std::string::npos)
        << r.out;
  }
  r = run("merge --out merged p2 p0 p1");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("merged 3 shards: 3 of 3 points feasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 points had warm-start neighbours in another shard and may differ from a "
                       "single run (map.json, merge.cross_shard_points): 0 1 2"),
            std::string::npos)
      << r.out;
  const std::vector<std::string> single_csv =
      csvWithoutWallTimes(slurp(dir_ / "single" / "map.csv"));
  const std::vector<std::string> merged_csv =
      csvWithoutWallTimes(slurp(dir_ / "merged" / "map.csv"));
  ASSERT_EQ(merged_csv.size(), 4u);
  EXPECT_EQ(merged_csv[0], single_csv[0]);
  json mj = json::parse(slurp(dir_ / "merged" / "map.json"));
  const json sj = json::parse(slurp(dir_ / "single" / "map.json"));
  EXPECT_EQ(mj["merge"]["cross_shard_points"].size(), 3u);
  EXPECT_EQ(mj["study"], sj["study"]);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(mj["points"][k]["values"], sj["points"][k]["values"]);

  // The default folders: results/STUDY-NAME-map/shard-K for a part, results/STUDY-NAME-map for
  // the merge and the scripts.
  r = run(map + " --shard 0/3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "results" / "spejbl-paper-map" / "shard-0" / "map.json"));

  // The Slurm scripts.
  r = run("map --study " + study +
          " --vary contact.sole_length_m=0.16:0.2:0.02 --jobs 2 --emit-slurm 3 --out slurm");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("submit-slurm.sh"), std::string::npos) << r.out;
  const std::string shards = slurp(dir_ / "slurm" / "map-shards.sbatch");
  const std::string merge = slurp(dir_ / "slurm" / "map-merge.sbatch");
  const std::string submit = slurp(dir_ / "slurm" / "submit-slurm.sh");
  const std::string out = fs::canonical(dir_).string() + "/slurm";
  EXPECT_NE(shards.find("#SBATCH --array=0-2\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --output=" + out + "/slurm-%A_%a.out\n"), std::string::npos)
      << shards;
  EXPECT_NE(shards.find(quoted(fs::canonical(GAITSTUDIO_CLI).string()) + " map '--study' " +
                        quoted(fs::absolute(paperStudyPath()).lexically_normal().string())),
            std::string::npos)
      << shards;
  EXPECT_NE(shards.find("--shard \"$shard/3\" --out '" + out + "'/shard-\"$shard\""),
            std::string::npos)
      << shards;
  EXPECT_NE(merge.find(" merge --out '" + out + "' '" + out + "/shard-0' '" + out + "/shard-1' '" +
                       out + "/shard-2'\n"),
            std::string::npos)
      << merge;
  EXPECT_NE(submit.find("--dependency=afterok:\"$array\""), std::string::npos) << submit;
  for (const char* f : {"map-shards.sbatch", "map-merge.sbatch", "submit-slurm.sh"}) {
    EXPECT_EQ(runProgram("bash -n " + quoted((dir_ / "slurm" / f).string())).status, 0) << f;
  }

  struct Bad {
    std::string args, expect;
  };
  const std::string vary = " --vary contact.sole_length_m=0.16:0.2:0.02 --out bad";
  fs::create_directories(dir_ / "no-part");
  for (const Bad& b : {
           Bad{"map --study " + study + vary + " --shard 3/3",
               "--shard '3/3': K must be 0 to 2 (shards are numbered from 0)"},
           Bad{"map --study " + study + vary + " --shard 0/0",
               "--shard '0/0': N must be at least 1"},
           Bad{"map --study " + study + vary + " --shard 1-3", "--shard '1-3': expected K/N"},
           Bad{"map --study " + study + vary + " --shard 0/4",
               "--shard 0/4: the map has 3 points, so at most 3 shards"},
           Bad{"map --study " + study + vary + " --shard 0/2 --emit-slurm 2",
               "--shard with --emit-slurm"},
           Bad{"map --study " + study + vary + " --emit-slurm 0", "--emit-slurm"},
           Bad{"map --study " + study + vary + " --emit-slurm 4",
               "--emit-slurm 4: the map has 3 points, so at most 3 shards"},
           Bad{"map --study " + study +
                   " --vary contact.sole_length_m=0.16:0.2:0.02 --emit-slurm 2 --out 'bad dir'",
               "cannot hold a path with whitespace"},
           Bad{"merge --out bad", "DIR is required"},
           Bad{"merge --out bad no-part", "no-part: no map.json"},
           Bad{"merge --out bad p0 p2", "no part for shard 1/3"},
           Bad{"merge --out bad p0 p1 p1 p2", "shard 1/3 again"},
           Bad{"merge --out bad single", "a whole map, not a part"},
       }) {
    SCOPED_TRACE(b.args);
    r = run(b.args);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
    EXPECT_FALSE(fs::exists(dir_ / "bad dir"));
  }
}

// Label `cluster`: the fixture scripts/slurm-localhost started a one-node cluster (SLURM_CONF
// names its slurm.conf). The map's scripts are emitted, submitted with their own
// submit-slurm.sh, waited for (at most 240 s), and the merged map compared with one run.
class SlurmCluster : public CliTest {};

TEST_F(SlurmCluster, AThreeShardMapsMergeIsTheSingleRunWhereverTheMergeDoesNotReportAPoint) {
  if (runProgram("{ command -v sbatch && command -v squeue && command -v scontrol; }").status != 0)
    GTEST_SKIP() << "Slurm's client programs (sbatch, squeue, scontrol) are not installed: bash "
                    "scripts/setup installs slurm-wlm, slurm-client and munge";
  const char* conf = std::getenv("SLURM_CONF");
  ASSERT_TRUE(conf != nullptr && fs::exists(conf))
      << "SLURM_CONF names no slurm.conf: the fixture cluster.slurm_localhost_start did not run";
  const std::string map = "map --study " + quoted(paperStudyPath()) +
                          " --vary timing.step_duration_s=0.4:0.8:0.05 --jobs 1";
  CliRun r = run(map + " --emit-slurm 3 --out cluster");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto start = std::chrono::steady_clock::now();
  r = runProgram("bash cluster/submit-slurm.sh");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::smatch ids;
  ASSERT_TRUE(
      std::regex_search(r.out, ids, std::regex("job array ([0-9]+) and the merge as job ([0-9]+)")))
      << r.out;
  const std::string array = ids[1], merge = ids[2];
  // The single run meanwhile, on this machine.
  const CliRun single = run(map + " --quiet --out single");
  ASSERT_EQ(single.status, 0) << single.out << single.err;
  // Until neither job is queued or running (no accounting: squeue, then scontrol's record).
  std::string state;
  for (;;) {
    const CliRun q = runProgram("squeue -h -o %i -j " + array + "," + merge);
    if (q.status == 0 && q.out.find_first_not_of(" \n") == std::string::npos) break;
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(240))
        << "the jobs did not finish in 240 s; squeue: " << runProgram("squeue").out;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  const double cluster_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const CliRun show = runProgram("scontrol show job " + merge);
  std::string logs;
  for (const auto& e : fs::directory_iterator(dir_ / "cluster"))
    if (e.path().extension() == ".out") logs += "--- " + e.path().string() + "\n" + slurp(e.path());
  ASSERT_NE(show.out.find("JobState=COMPLETED"), std::string::npos) << show.out << logs;
  std::cout << "the 3-shard map on Slurm: submitted to merged in " << cluster_s << " s\n";

  const json mj = json::parse(slurp(dir_ / "cluster" / "map.json"));
  const json sj = json::parse(slurp(dir_ / "single" / "map.json"));
  ASSERT_EQ(mj["points"].size(), 9u);
  ASSERT_EQ(sj["points"].size(), 9u);
  std::set<int> reported;
  for (const json& c : mj["merge"]["cross_shard_points"]) reported.insert(c["point"].get<int>());
  EXPECT_EQ(reported, (std::set<int>{2, 3, 5, 6})) << "9 points in shards 0-2, 3-5, 6-8";
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(mj["merge"]["parts"][static_cast<size_t>(k)]["folder"],
              fs::canonical(dir_).string() + "/cluster/shard-" + std::to_string(k));
  for (size_t k = 0; k < 9; ++k) {
    SCOPED_TRACE("point " + std::to_string(k));
    const json& a = mj["points"][k];
    const json& b = sj["points"][k];
    EXPECT_EQ(a["values"], b["values"]);
    ASSERT_TRUE(a.contains("solution") && b.contains("solution"));
    const double Ja = a["solution"]["cost_J"].get<double>(),
                 Jb = b["solution"]["cost_J"].get<double>();
    if (!reported.count(static_cast<int>(k))) {
      // Not reported: the same solves as the single run, so the same J (to 1e-9 relative) and
      // the same feasibility.
      EXPECT_EQ(a["feasible"], b["feasible"]);
      EXPECT_NEAR(Ja, Jb, 1e-9 * std::abs(Jb));
    } else {
      // Reported: solved in its shard, from its own start and its shard's neighbours; its J
      // may differ. Checked: it is a solve of that point (a gait with J > 0).
      EXPECT_GT(Ja, 0.0);
      std::cout << "point " << k << " (reported): J " << Ja << " merged, " << Jb << " single run"
                << (a["feasible"] == b["feasible"] ? "" : ", feasibility differs") << "\n";
    }
  }
}

}  // namespace
}  // namespace gs::test
