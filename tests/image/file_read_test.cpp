// read_regular_file (src/image/file_read.h): regular files only, opened so that a FIFO
// cannot block, within max_file_bytes of the limits in effect; every refusal names
// the path and the reason or the limit (issue 17).
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "image/file_read.h"
#include "test_util.h"

using namespace coray;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return test_temp_dir("coray_file_read_test"); }

// The FileReadError message of reading `path`, and its kind; "" when it read.
std::string error_of(const fs::path& path, FileReadError::Kind* kind = nullptr) {
  try {
    read_regular_file(path.string(), "test file");
  } catch (const FileReadError& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

void FileRead_regular_file_reads_whole(void**) {
  const fs::path p = temp_dir() / "data.bin";
  std::string data(100000, '\0');
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = char(i * 7);
  std::ofstream(p, std::ios::binary) << data;
  const std::vector<uint8_t> bytes = read_regular_file(p.string(), "test file");
  assert_true(std::string(bytes.begin(), bytes.end()) == data);
  assert_true(read_regular_file_text(p.string(), "test file") == data);
}

// A FIFO without a writer: a blocking open would never return.
void FileRead_fifo_is_refused_without_blocking(void**) {
  const fs::path p = temp_dir() / "fifo";
  fs::remove(p);
  assert_int_equal(mkfifo(p.c_str(), 0600), 0);
  FileReadError::Kind kind = FileReadError::Kind::kTooLarge;
  const std::string e = error_of(p, &kind);
  assert_true(e == p.string() + ": cannot open test file: not a regular file (a FIFO)");
  assert_int_equal(int(kind), int(FileReadError::Kind::kIo));
  bool threw = false;
  try {
    check_regular_file(p.string(), "test file");
  } catch (const FileReadError&) {
    threw = true;
  }
  assert_true(threw);
}

void FileRead_folder_and_missing_file_are_refused(void**) {
  assert_true(error_of(temp_dir()) == temp_dir().string() + ": cannot open test file: not a regular file (a folder)");
  const fs::path missing = temp_dir() / "none";
  assert_true(error_of(missing) == missing.string() + ": cannot open test file: no such file");
}

void FileRead_size_over_the_limit_is_refused_before_reading(void**) {
  const fs::path p = temp_dir() / "big.bin";
  std::ofstream(p, std::ios::binary) << std::string(5000, 'x');
  assert_true(error_of(p).empty());
  ReadLimits limits;
  limits.max_file_bytes = 4096;
  {
    const ReadLimitsScope scope(limits);
    assert_int_equal(current_read_limits().max_file_bytes, 4096);
    FileReadError::Kind kind = FileReadError::Kind::kIo;
    const std::string e = error_of(p, &kind);
    assert_true(e == p.string() + ": test file of 5000 bytes is over the limit max_file_bytes = 4096 (device config)");
    assert_int_equal(int(kind), int(FileReadError::Kind::kTooLarge));
  }
  // The scope ended: the defaults hold again.
  assert_int_equal(current_read_limits().max_file_bytes, ReadLimits{}.max_file_bytes);
  assert_true(error_of(p).empty());
}

int remove_temp_dir(void**) {
  std::error_code ec;
  fs::remove_all(temp_dir(), ec);
  return 0;
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(FileRead_regular_file_reads_whole),
      cmocka_unit_test(FileRead_fifo_is_refused_without_blocking),
      cmocka_unit_test(FileRead_folder_and_missing_file_are_refused),
      cmocka_unit_test(FileRead_size_over_the_limit_is_refused_before_reading),
  };
  return cmocka_run_group_tests(tests, nullptr, remove_temp_dir);
}
