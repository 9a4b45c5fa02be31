// The HDF5 error capture (engine/io/hdf5_access.h) in a thread other than the one that opened
// the file, as the batch runner's writer thread is: a failing HDF5 call there prints nothing
// on stderr (no "HDF5-DIAG" stack), its message reaches the ResultsFileError, and once the
// thread has ended the library closes cleanly (no "HDF5: infinite loop closing library" from
// an error stack the thread left behind).

#include "engine/io/hdf5_access.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <cstdio>
#include <string>
#include <thread>

#include "tests/io/results_fixtures.h"

namespace buckle::io::test {
namespace {

TEST(Hdf5ErrorCapture, AFailureInAnotherThreadPrintsNothingAndClosesCleanly) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  ResultsFile::create(path, test_layout(4), shard_root(4), test_nominal(), false).close();
  {
    h5::install_error_capture();
    H5::H5File(path, H5F_ACC_RDWR).unlink("/samples/seed");  // read_row then fails in HDF5
  }
  const std::string err_file = dir.file("stderr.txt"), message_file = dir.file("message.txt");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(err_file.c_str(), "w", stderr);
    int code = 0;
    {
      const ResultsFile f = ResultsFile::open_existing(path, false);
      std::thread reader([&] {
        try {
          f.read_row(0);
          code = 1;
        } catch (const ResultsFileError& e) {
          if (FILE* out = std::fopen(message_file.c_str(), "w")) {
            std::fputs(e.what(), out);
            std::fclose(out);
          }
        }
      });
      reader.join();
    }
    H5close();  // the library's exit handler, now: it reports what it cannot close on stderr
    std::fflush(stderr);
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_EQ(read_bytes(err_file), "");
  const std::string message = read_bytes(message_file);
  EXPECT_NE(message.find("cannot read row 0"), std::string::npos) << message;
  EXPECT_NE(message.find("'seed' doesn't exist"), std::string::npos) << message;
}

}  // namespace
}  // namespace buckle::io::test
