// Hostile input and output paths, run through the programs as a user (or an attacker)
// would: outputs never leave -o, never replace special files or links, a failed run
// leaves none of its outputs, and every error is one line with the real reason.
#include "process_fixture.h"
#include "test_util.h"

#include <edgegrasp/io/output_files.h>

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using edgegrasp::test::app;
using edgegrasp::test::slurp;

class HostileIo : public edgegrasp::test::ProcessTest {
protected:
  // Every path below the test folder, with its kind and size, links not followed.
  std::map<std::string, std::string>
  snapshot()
  {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string p = e.path().lexically_relative(dir_).string();
      if (p == "stdout.txt" || p == "stderr.txt")
        continue;
      const fs::file_status s = e.symlink_status();
      out[p] = fs::is_symlink(s) ? "link " + fs::read_symlink(e.path()).string()
               : fs::is_regular_file(s)
                   ? "file " + std::to_string(fs::file_size(e.path()))
                   : "other";
    }
    return out;
  }
  // Hidden temp files (".<name>.tmp<pid>_<n>.<ext>") anywhere below the test folder.
  std::vector<std::string>
  leftoverTemps()
  {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 1 && n[0] == '.' && n.find(".tmp") != std::string::npos)
        out.push_back(e.path().string());
    }
    return out;
  }
};

} // namespace

// Row 5: /dev/full, a FIFO and a symlink as -o are refused and stay what they were.
TEST_F(HostileIo, SpecialFilesAndLinksAsOutputAreRefusedAndKept)
{
  const std::string pcd = sample();
  struct stat before {};
  ASSERT_EQ(::stat("/dev/full", &before), 0);
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o /dev/full"), 1);
  expectOneLineError("-o /dev/full: is a device, FIFO or socket");
  struct stat after {};
  ASSERT_EQ(::stat("/dev/full", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));

  ASSERT_EQ(::mkfifo(path("fifo.json").c_str(), 0600), 0);
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("fifo.json")), 1);
  expectOneLineError("is a device, FIFO or socket");
  EXPECT_TRUE(fs::is_fifo(path("fifo.json")));

  std::ofstream(path("target.json")) << "keep me\n";
  fs::create_symlink(path("target.json"), path("link.json"));
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("link.json")), 1);
  expectOneLineError("is a symbolic link; refusing to replace it");
  EXPECT_TRUE(fs::is_symlink(path("link.json")));
  EXPECT_EQ(slurp(path("target.json")), "keep me\n");

  // The same guard covers the other programs' outputs.
  EXPECT_EQ(run(app("edgegrasp_edges") + " " + pcd + " -o " + path("link.json")), 1);
  expectOneLineError("is a symbolic link");
  EXPECT_EQ(run(app("edgegrasp_synth") + " " + edgegrasp::test::sourceDir() +
                "/samples/scenes/box_top.yaml -o " + path("fifo.json")),
            1);
  expectOneLineError("is a device, FIFO or socket");
  EXPECT_EQ(slurp(path("target.json")), "keep me\n");
}

// Row 9: a directory or an empty name as -o; the message carries the real reason.
TEST_F(HostileIo, DirectoryOrEmptyOutputNameIsNamed)
{
  const std::string pcd = sample();
  fs::create_directory(path("d"));
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("d")), 1);
  expectOneLineError("-o " + path("d") + ": is a directory");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o ''"), 1);
  expectOneLineError("-o '': an empty output name");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("nowhere/x.json")), 1);
  expectOneLineError("folder " + path("nowhere") + " does not exist (No such file");
  EXPECT_EQ(err_.find("Success"), std::string::npos) << err_;
}

// Row 8: an output that cannot be written means no output at all.
TEST_F(HostileIo, OneUnwritableOutputMeansNoOutputAtAll)
{
  const std::string pcd = sample();
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("g.json") +
                " --overlay " + path("missing/g.png")),
            1);
  expectOneLineError("--overlay " + path("missing/g.png"));
  EXPECT_FALSE(fs::exists(path("g.json")));
  EXPECT_EQ(run(app("edgegrasp_edges") + " " + pcd + " -o " + path("e.pcd") +
                " --png " + path("missing/e.png")),
            1);
  expectOneLineError("--png " + path("missing/e.png"));
  EXPECT_FALSE(fs::exists(path("e.pcd")));
  // A picture name that is no PNG's: refused before any work, as a usage error.
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("g.json") +
                " --overlay " + path("g.notapicture")),
            2);
  expectOneLineError("the picture's name must end in .png");
  EXPECT_FALSE(fs::exists(path("g.json")));
  EXPECT_TRUE(leftoverTemps().empty());
}

// Row 6 and the goal: links and odd names in the input folder, links planted in the
// output folder; nothing is written outside -o and every link gets its own output.
TEST_F(HostileIo, BatchOutputsNeverLeaveTheOutputFolder)
{
  const std::string pcd = sample();
  fs::create_directories(path("elsewhere/deep"));
  fs::copy_file(pcd, path("elsewhere/deep/real.pcd"));
  fs::create_directories(path("in/sub"));
  fs::create_symlink("../elsewhere/deep/real.pcd", path("in/a.pcd"));
  fs::create_symlink("../elsewhere/deep/real.pcd", path("in/b.pcd"));
  fs::create_symlink("../../elsewhere/deep/real.pcd", path("in/sub/c.pcd"));
  fs::copy_file(pcd, path("in/..odd...pcd"));
  fs::create_directories(path("out"));
  fs::create_directories(path("trap"));
  fs::create_symlink(path("trap"), path("out/sub")); // a planted link in -o
  const auto before = snapshot();
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + path("in") + " -o " + path("out") +
                " --overlay " + path("pics")),
            1);
  EXPECT_TRUE(fs::exists(path("out/a.json")));
  EXPECT_TRUE(fs::exists(path("out/b.json"))); // two links, two outputs
  EXPECT_TRUE(fs::exists(path("out/..odd...json")));
  EXPECT_TRUE(fs::is_empty(path("trap")));
  EXPECT_NE(err_.find("out/sub: a symbolic link inside the output folder"),
            std::string::npos)
      << err_;
  const auto after = snapshot();
  for (const auto& [p, kind] : after) {
    const bool inside = p.rfind("out/", 0) == 0 || p.rfind("pics/", 0) == 0 ||
                        p == "out" || p == "pics";
    if (!inside) {
      ASSERT_TRUE(before.count(p)) << p << " was written outside -o and --overlay";
      EXPECT_EQ(before.at(p), kind) << p << " changed";
    }
  }
  EXPECT_TRUE(leftoverTemps().empty());
}

// Row 18: entries named *.pcd that are not files are reported, not passed over.
TEST_F(HostileIo, BatchReportsDanglingLinksFifosAndFoldersNamedPcd)
{
  const std::string pcd = sample();
  fs::create_directories(path("in/x.pcd"));
  fs::copy_file(pcd, path("in/good.pcd"));
  fs::create_symlink(path("gone.pcd"), path("in/dangling.pcd"));
  ASSERT_EQ(::mkfifo(path("in/fifo.pcd").c_str(), 0600), 0);
  EXPECT_EQ(run("timeout 60 " + app("edgegrasp_pcd") + " " + path("in") + " -o " +
                path("out")),
            1);
  EXPECT_NE(err_.find("dangling.pcd: dangling symbolic link"), std::string::npos)
      << err_;
  EXPECT_NE(err_.find("fifo.pcd: not a regular file"), std::string::npos) << err_;
  EXPECT_NE(err_.find("x.pcd: is a directory"), std::string::npos) << err_;
  EXPECT_NE(out_.find("processed 1/4 files, 3 failed"), std::string::npos) << out_;
  EXPECT_TRUE(fs::exists(path("out/good.json")));
}

// Row 7: SIGTERM at any moment of a batch run with pictures leaves no temp files.
TEST_F(HostileIo, TerminatedBatchLeavesNoTempFiles)
{
  const std::string pcd = sample("table_mixed");
  fs::create_directories(path("in"));
  for (int k = 0; k < 12; ++k)
    fs::copy_file(pcd, path("in/f" + std::to_string(k) + ".pcd"));
  // The hook holds each file's written temps 400 ms before placing them: most kills
  // land while temps are on disk.
  for (const char* delay : {"0.3", "0.6", "0.9", "1.4", "1.9"}) {
    run(std::string("EDGEGRASP_TEST_HOLD_TEMPS_MS=400 timeout -s TERM ") + delay + " " +
        app("edgegrasp_pcd") + " " + path("in") + " -o " + path("out") + " --overlay " +
        path("pics"));
    EXPECT_TRUE(leftoverTemps().empty()) << "after SIGTERM at " << delay << " s";
  }
  // Every JSON that exists is whole (placed by rename).
  for (const auto& e : fs::directory_iterator(path("out")))
    EXPECT_NE(slurp(e.path().string()).find("\"schema\""), std::string::npos)
        << e.path();
}

namespace {

// The reproducers of the hostile-input table: a valid 3x3 binary header and a 108-byte
// body, changed as each row says; the text each error must carry.
struct Reproducer {
  const char* name;
  std::string bytes;
  const char* expect;
};

std::vector<Reproducer>
pcdReproducers()
{
  const auto head = [](const std::string& count, const std::string& extra_before_fields,
                       const std::string& data) {
    return "VERSION 0.7\n" + extra_before_fields +
           "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + "COUNT " + count +
           "\nWIDTH 3\nHEIGHT 3\nPOINTS 9\nDATA " + data + "\n";
  };
  const std::string body(108, '\x01');
  std::string second_size = head("1 1 1", "", "binary");
  second_size.insert(second_size.find("COUNT"), "SIZE 1 1 1\n");
  std::string width0 = head("1 1 1", "", "binary");
  width0.replace(width0.find("WIDTH 3"), 7, "WIDTH 0");
  std::string frac = head("1 1 1", "", "binary");
  frac.replace(frac.find("WIDTH 3"), 7, "WIDTH 64.5");
  std::string after_fields = head("1 1 1", "", "binary");
  after_fields.insert(after_fields.find("SIZE"), "BAR 2\n");
  std::string ascii = head("1 1 1", "", "ascii");
  std::string rows;
  for (int i = 0; i < 9; ++i)
    rows += "0.1 0.2 0.9\n";
  std::string garbage = rows;
  garbage.replace(garbage.find("0.2"), 3, "x#y");
  return {
      {"unknown_keyword", head("1 1 1", "FOO\n", "binary") + body,
       "unknown keyword 'FOO'"},
      {"negative_count", head("1 1 -1", "", "binary") + body,
       "COUNT of field 'z' is '-1'"},
      {"negative_count_5",
       "VERSION 0.7\nFIELDS x y z a b\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
       "COUNT 1 1 1 -1 1\nWIDTH 3\nHEIGHT 3\nPOINTS 9\nDATA binary\n" +
           std::string(180, '\x01'),
       "COUNT of field 'a' is '-1'"},
      {"negative_count_ascii", head("1 1 -1", "", "ascii") + rows,
       "COUNT of field 'z'"},
      {"second_size", second_size + body, "SIZE appears a second time"},
      {"keyword_after_fields", after_fields + body, "unknown keyword 'BAR'"},
      {"width_zero", width0 + body, "WIDTH is '0'"},
      {"width_fraction", frac + body, "WIDTH is '64.5'"},
      {"ascii_garbage", ascii + garbage, "field 'y': 'x#y' is not a number"},
      {"ascii_short", ascii + rows.substr(0, rows.size() - 4),
       "ends inside this point"},
      {"ascii_extra", ascii + rows + "1 2 3\n", "data after the last of the 9 points"},
      {"ascii_huge",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
       "WIDTH 5000\nHEIGHT 5000\nPOINTS 25000000\nDATA ascii\n" +
           rows,
       "truncated ascii PCD"},
  };
}

} // namespace

// Every PCD row of the table, through the program: one line naming the file and the
// field, exit 1, no output; in a batch, each bad file skipped and the good one done.
TEST_F(HostileIo, EveryMalformedPcdIsOneLineNoOutputAndSkippedInABatch)
{
  const std::string good = sample();
  fs::create_directories(path("batch"));
  fs::copy_file(good, path("batch/good.pcd"));
  const auto cases = pcdReproducers();
  for (const Reproducer& r : cases) {
    const std::string in = path(std::string(r.name) + ".pcd");
    std::ofstream(in, std::ios::binary) << r.bytes;
    std::ofstream(path("batch/" + std::string(r.name) + ".pcd"), std::ios::binary)
        << r.bytes;
    EXPECT_EQ(run("timeout 60 " + app("edgegrasp_pcd") + " " + in + " -o " +
                  path("out.json")),
              1)
        << r.name;
    expectOneLineError(in + ": ");
    EXPECT_NE(err_.find(r.expect), std::string::npos) << r.name << ": " << err_;
    EXPECT_FALSE(fs::exists(path("out.json"))) << r.name;
    EXPECT_EQ(run("timeout 60 " + app("edgegrasp_edges") + " " + in + " -o " +
                  path("out.pcd")),
              1)
        << r.name;
    EXPECT_FALSE(fs::exists(path("out.pcd"))) << r.name;
  }
  EXPECT_EQ(run("timeout 120 " + app("edgegrasp_pcd") + " " + path("batch") + " -o " +
                path("bout")),
            1);
  for (const Reproducer& r : cases) {
    EXPECT_NE(err_.find(std::string(r.name) + ".pcd: "), std::string::npos) << r.name;
    EXPECT_FALSE(fs::exists(path("bout/" + std::string(r.name) + ".json"))) << r.name;
  }
  EXPECT_TRUE(fs::exists(path("bout/good.json")));
  EXPECT_NE(out_.find("processed 1/" + std::to_string(cases.size() + 1) + " files"),
            std::string::npos)
      << out_;
  // A bad file deeper down leaves no empty folders in the output.
  fs::create_directories(path("deep/a/b"));
  std::ofstream(path("deep/a/b/bad.pcd")) << "garbage\n";
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + path("deep") + " -o " + path("dout") +
                " --overlay " + path("dpng")),
            1);
  EXPECT_FALSE(fs::exists(path("dout/a")));
  EXPECT_FALSE(fs::exists(path("dpng/a")));
}

// Row 11: a directory as a profile.
TEST_F(HostileIo, DirectoryAsProfileIsOneLine)
{
  const std::string pcd = sample();
  fs::create_directories(path("g.yaml"));
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("o.json") +
                " --gripper " + path("g.yaml")),
            1);
  expectOneLineError(path("g.yaml") + ": is a directory");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("o.json") +
                " --camera " + path("g.yaml")),
            1);
  expectOneLineError(path("g.yaml") + ": is a directory");
  EXPECT_FALSE(fs::exists(path("o.json")));
}

// From a red-team pass: a temp name that could be guessed let a planted link redirect
// the write outside -o. Temps are now unpredictable and created exclusively, never
// through a link.
TEST_F(HostileIo, PlantedTempLinkIsNeverWrittenThrough)
{
  fs::create_directories(path("t"));
  std::ofstream(path("victim")) << "keep\n";
  for (int n = 0; n < 4; ++n)
    fs::create_symlink(path("victim"), path("t/.out.tmp" + std::to_string(::getpid()) +
                                            "_" + std::to_string(n) + ".json"));
  edgegrasp::io::OutputSet set;
  set.writeText(path("t/out.json"), "{}\n");
  set.commit();
  EXPECT_EQ(slurp(path("victim")), "keep\n");
  EXPECT_FALSE(fs::is_symlink(path("t/out.json")));
  EXPECT_EQ(slurp(path("t/out.json")), "{}\n");
}

TEST_F(HostileIo, SynthRefusesTwoScenesOfOneName)
{
  fs::create_directories(path("a"));
  fs::create_directories(path("b"));
  const std::string scene =
      edgegrasp::test::sourceDir() + "/samples/scenes/box_top.yaml";
  fs::copy_file(scene, path("a/box.yaml"));
  fs::copy_file(scene, path("b/box.yaml"));
  EXPECT_EQ(run(app("edgegrasp_synth") + " " + path("a/box.yaml") + " " +
                path("b/box.yaml") + " -o " + path("out")),
            1);
  expectOneLineError("scene name 'box' is also");
  EXPECT_FALSE(fs::exists(path("out/box.pcd")));
}
