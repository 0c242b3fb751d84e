// Issue 16 items 1-5: a command never destroys an input, never replaces a special file, makes its
// temporaries exclusively, removes them on SIGINT/SIGTERM, and writes all its outputs or none,
// checked before any computation. Each test is the command from the issue.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "semireg/domain/dump/image_io.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "support/paths.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

namespace fs = std::filesystem;

std::string q(const std::string& s) { return shell_quote(s); }

//! A copy of a catalog mesh in `dir` (the tests overwrite-protect it, not the catalog).
std::string copy_mesh(const TempDir& dir, const std::string& name) {
  const std::string path = dir.path(name);
  fs::copy_file(mesh_path(name), path);
  return path;
}

//! Files in `dir` whose name holds the temporary infix.
int count_temporaries(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".semireg-tmp-") != std::string::npos) ++n;
  return n;
}

const char* kFast = "--levels 2 --domain simplify --base-faces 200";

TEST(OutputSafety, OutputEqualToInputIsRefusedAndTheInputKept) {
  TempDir d;
  const std::string x = copy_mesh(d, "mushroom.off");
  const std::string before = slurp(x);
  ToolRun r = run_tool(d, "convert " + q(x) + " -o " + q(x) + " --force-name " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("same file as the input"), std::string::npos) << r.err;
  r = run_tool(d, "decompose " + q(x) + " -o " + q(x));
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_tool(d,
               "convert " + q(x) + " -o " + q(d.path("x.smr")) + " --report " + q(x) + " " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  // Another spelling and a hard link are the same file too.
  r = run_tool(d, "decompose " + q(x) + " -o " + q(d.dir() + "/./mushroom.off"));
  EXPECT_EQ(r.code, 2) << r.err;
  fs::create_hard_link(x, d.path("link.off"));
  r = run_tool(d, "decompose " + q(x) + " -o " + q(d.path("link.off")));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(slurp(x), before);
  EXPECT_FALSE(fs::exists(d.path("x.smr")));
}

TEST(OutputSafety, DumpPanelsNeverReplaceTheInput) {
  // The input is named like a panel (base.obj) inside the --dump-dir: the dump must not replace
  // it, and the failed command leaves no other output either.
  TempDir d;
  fs::create_directories(d.path("dump"));
  const std::string in = d.path("dump/base.obj");
  fs::copy_file(mesh_path("mushroom.off"), d.path("m.off"));
  ASSERT_EQ(run_tool(d, "decompose " + q(d.path("m.off")) + " -o " + q(in)).code, 0);
  const std::string before = slurp(in);
  const ToolRun r = run_tool(
      d, "decompose " + q(in) + " -o " + q(d.path("b.obj")) + " --dump-dir " + q(d.path("dump")));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("is an input of this command"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(in), before);
  EXPECT_FALSE(fs::exists(d.path("b.obj")));
  EXPECT_EQ(count_temporaries(d.path("dump")), 0);
}

TEST(OutputSafety, ReportEqualToOutputIsRefused) {
  TempDir d;
  const std::string out = d.path("m.smr");
  ToolRun r = run_tool(d, "convert " + q(mesh_path("mushroom.off")) + " -o " + q(out) +
                              " --report " + q(out) + " " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("same file as the output -o"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(OutputSafety, WrongExtensionNeedsForceName) {
  TempDir d;
  const std::string mesh = q(mesh_path("mushroom.off"));
  ToolRun r = run_tool(d, "convert " + mesh + " -o " + q(d.path("x.obj")) + " " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--force-name"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path("x.obj")));
  r = run_tool(d, "convert " + mesh + " -o " + q(d.path("x.obj")) + " --force-name " + kFast);
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_tool(d, "levels " + q(d.path("x.obj")) + " -o " + q(d.path("lv")));  // a real .smr
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_tool(d, "decompose " + mesh + " -o " + q(d.path("base.smr")));
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST(OutputSafety, SpecialFilesAndSymlinksAreNotReplaced) {
  TempDir d;
  const std::string mesh = q(mesh_path("mushroom.off"));
  ASSERT_EQ(::mkfifo(d.path("fifo.smr").c_str(), 0600), 0);
  ToolRun r = run_tool(d, "convert " + mesh + " -o " + q(d.path("fifo.smr")) + " " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  struct stat st;
  ASSERT_EQ(::lstat(d.path("fifo.smr").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));

  r = run_tool(d, "decompose " + mesh + " -o /dev/null --force-name");  // unknown option: usage
  EXPECT_EQ(r.code, 2);
  r = run_tool(d, "convert " + mesh + " -o /dev/null --force-name " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  ASSERT_EQ(::lstat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));

  const std::string victim = d.write("victim.txt", "keep me");
  fs::create_symlink(victim, d.path("link.smr"));
  r = run_tool(d, "convert " + mesh + " -o " + q(d.path("link.smr")) + " " + kFast);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(fs::is_symlink(d.path("link.smr")));
  EXPECT_EQ(slurp(victim), "keep me");
}

TEST(OutputSafety, PlantedTemporaryNamesAreNotFollowed) {
  // Temporaries have random names made with O_EXCL|O_NOFOLLOW: symlinks planted under every name
  // the old scheme used (.x.tmpNNNNNN.smr) are never written through.
  TempDir d;
  const std::string victim = d.write("victim.txt", "keep me");
  for (int i = 0; i < 200; ++i)
    fs::create_symlink(victim, d.path(".x.tmp" + std::to_string(i) + ".smr"));
  ToolRun r = run_tool(
      d, "convert " + q(mesh_path("mushroom.off")) + " -o " + q(d.path("x.smr")) + " " + kFast);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(victim), "keep me");
  EXPECT_EQ(count_temporaries(d.dir()), 0);
  // A written file gets the umask's permissions, not a temporary's 0600.
  struct stat st;
  ASSERT_EQ(::stat(d.path("x.smr").c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
}

// Item 3, "same for the PNG dumps": OpenImageIO needs a file name, so it must get the
// exclusively created temporary through its descriptor (/proc/self/fd/N), never a name in the
// directory that someone could have planted a symlink under.
TEST(OutputSafety, NamedWritersAndPngDumpsGetTheExclusiveTemporary) {
  TempDir d;
  const std::string target = d.path("panel.png");
  std::string seen, temporary;
  write_file_atomically_named(target, [&](const std::string& name) {
    seen = name;
    char buf[4096];
    const ssize_t n = ::readlink(name.c_str(), buf, sizeof buf - 1);
    ASSERT_GT(n, 0) << name;
    temporary.assign(buf, static_cast<std::size_t>(n));
    struct stat st;
    ASSERT_EQ(::lstat(temporary.c_str(), &st), 0) << temporary;
    EXPECT_TRUE(S_ISREG(st.st_mode)) << temporary;
    EXPECT_EQ(st.st_size, 0) << "a fresh file, not an existing one: " << temporary;
    FILE* f = std::fopen(name.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("data", f);
    std::fclose(f);
  });
  EXPECT_EQ(seen.rfind("/proc/self/fd/", 0), 0u) << seen;
  EXPECT_EQ(fs::path(temporary).parent_path(), fs::path(d.dir())) << temporary;
  EXPECT_NE(fs::path(temporary).filename().string().find(kTemporaryInfix), std::string::npos)
      << temporary;
  EXPECT_EQ(slurp(target), "data");
  EXPECT_EQ(count_temporaries(d.dir()), 0);
  // write_png, the dumps' writer, goes the same way and leaves a real PNG and nothing else.
  domain::write_png(d.path("p.png"), 2, 2, std::vector<domain::Rgb>(4, domain::Rgb{1, 0, 0}));
  EXPECT_EQ(slurp(d.path("p.png")).substr(1, 3), "PNG");
  EXPECT_EQ(count_temporaries(d.dir()), 0);
}

TEST(OutputSafety, BadOutputPathsFailBeforeTheComputation) {
  TempDir d;
  const std::string mesh = q(mesh_path("bunny00.off"));
  for (const std::string& out :
       {std::string("''"), std::string("/nonexistent/x.smr"), q(d.dir() + "/"), q(d.dir())}) {
    const auto t0 = std::chrono::steady_clock::now();
    ToolRun r = run_tool(d, "convert " + mesh + " -o " + out);  // the full default conversion
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 2) << out << ": " << r.err;
    EXPECT_LT(s, 1.5) << out;  // bunny00's conversion takes seconds; the check milliseconds
    EXPECT_EQ(r.err.rfind("semireg: error: -o", 0), 0u) << r.err;
  }
  ::chmod(d.dir().c_str(), 0500);
  if (::access(d.dir().c_str(), W_OK) != 0) {  // (root can write anyway)
    ToolRun r = run_tool(
        d, "convert " + mesh + " -o " + q(d.path("x.smr")) + " --report " + q(d.path("r.json")));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("not writable"), std::string::npos) << r.err;
  }
  ::chmod(d.dir().c_str(), 0700);
}

TEST(OutputSafety, UnwritableReportLeavesNoHierarchy) {
  // /proc takes no new files. A user is refused before the conversion (exit 2); root passes the
  // access() check, so the report's temporary fails after it (exit 4): either way no .smr stays.
  TempDir d;
  ToolRun r = run_tool(d, "convert " + q(mesh_path("mushroom.off")) + " -o " + q(d.path("m.smr")) +
                              " --report /proc/semireg-report.json " + kFast);
  EXPECT_EQ(r.code, ::access("/proc", W_OK) == 0 ? 4 : 2) << r.err;
  EXPECT_NE(r.err.find("semireg-report.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path("m.smr")));
  EXPECT_EQ(count_temporaries(d.dir()), 0);
}

//! In a forked child: becomes `semireg args`.
[[noreturn]] void exec_tool(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  const std::string tool = tool_path();
  argv.push_back(const_cast<char*>(tool.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(tool.c_str(), argv.data());
  ::_exit(127);
}

//! Runs `semireg args` in a child with its stdout/stderr in `dir`, a file size limit of
//! `max_bytes` (SIGXFSZ ignored, so writes fail with EFBIG as on a full disk); the exit code.
int run_with_file_limit(const TempDir& dir, const std::vector<std::string>& args,
                        rlim_t max_bytes) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(dir.path("stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    ::dup2(fd, 1);
    ::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit lim { max_bytes, max_bytes };
    ::setrlimit(RLIMIT_FSIZE, &lim);
    exec_tool(args);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(OutputSafety, FailedWriteLeavesNoOutputAtAll) {
  // A file size limit stands in for a full disk: the finest level cannot be written, so no level
  // (and no temporary) may stay, and a directory levels made goes again.
  TempDir d;
  const std::string smr = d.path("m.smr");
  ToolRun r = run_tool(d, "convert " + q(mesh_path("mushroom.off")) + " -o " + q(smr) +
                              " --levels 4 --domain simplify --base-faces 200");
  ASSERT_EQ(r.code, 0) << r.err;
  // level_0 (~200 faces) is a few KB, level_3 (~12800 faces) several hundred KB.
  r = run_tool(d, "levels " + q(smr) + " -o " + q(d.path("all")));
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_LT(fs::file_size(d.path("all/level_0.obj")), 100000u);
  ASSERT_GT(fs::file_size(d.path("all/level_3.obj")), 100000u);

  fs::create_directories(d.path("keep"));
  EXPECT_EQ(run_with_file_limit(d, {"levels", smr, "-o", d.path("keep")}, 100000), 4)
      << slurp(d.path("stderr.txt"));
  EXPECT_TRUE(fs::is_empty(d.path("keep"))) << "a failed levels left files";
  EXPECT_EQ(run_with_file_limit(d, {"levels", smr, "-o", d.path("new/levels")}, 100000), 4);
  EXPECT_FALSE(fs::exists(d.path("new/levels"))) << "the directory levels made stays";

  // convert: the .smr (about 100 KB at 3 levels) fails, so the report (a few KB) must not stay.
  EXPECT_EQ(run_with_file_limit(
                d,
                {"convert", mesh_path("mushroom.off"), "-o", d.path("c.smr"), "--report",
                 d.path("c.json"), "--levels", "4", "--domain", "simplify", "--base-faces", "200"},
                50000),
            4);
  // decompose: a panel fails (param.png is ~110 KB); the dump directory it made goes again.
  EXPECT_EQ(run_with_file_limit(d,
                                {"decompose", mesh_path("mushroom.off"), "-o", d.path("b.obj"),
                                 "--dump-dir", d.path("newdump")},
                                50000),
            4);
  EXPECT_FALSE(fs::exists(d.path("newdump")));
  EXPECT_FALSE(fs::exists(d.path("b.obj")));
  EXPECT_FALSE(fs::exists(d.path("c.smr")));
  EXPECT_FALSE(fs::exists(d.path("c.json")));
  EXPECT_EQ(count_temporaries(d.dir()), 0);
}

//! Starts `semireg args` (output discarded); its pid.
pid_t spawn_tool(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open("/dev/null", O_WRONLY);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    exec_tool(args);
  }
  return pid;
}

void expect_signal_removes_temporaries(int sig) {
  // decompose --dump-dir writes its panels while it computes; they wait as temporaries until the
  // end. The signal in that window must remove them and end the process by that signal.
  TempDir d;
  const std::string dump = d.path("dump");
  const pid_t pid = spawn_tool(
      {"decompose", mesh_path("bunny00.off"), "-o", d.path("b.obj"), "--dump-dir", dump});
  ASSERT_GT(pid, 0);
  bool seen = false;
  int status = 0;
  for (int i = 0; i < 3000 && !seen; ++i) {  // up to 30 s
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::error_code ec;
    if (fs::is_directory(dump, ec)) seen = count_temporaries(dump) > 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
  }
  ASSERT_TRUE(seen) << "no temporary appeared in " << dump;
  ASSERT_EQ(::kill(pid, sig), 0);
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
  EXPECT_EQ(count_temporaries(dump), 0);
  EXPECT_FALSE(fs::exists(d.path("b.obj")));
}

TEST(OutputSafety, SigintRemovesTemporaries) { expect_signal_removes_temporaries(SIGINT); }
TEST(OutputSafety, SigtermRemovesTemporaries) { expect_signal_removes_temporaries(SIGTERM); }

}  // namespace
}  // namespace semireg::test
