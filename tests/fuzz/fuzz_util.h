// Shared by the libFuzzer targets of tests/fuzz/ (docs/RELIABILITY.md, "Fuzzing"): a scratch
// directory of the process for the input files, and the rule every target applies to the
// exceptions of a reader. A reader fails the way it documents (std::runtime_error naming the
// file); anything else is a finding: a crash or sanitizer report, another exception type, a
// message that does not name the file, or a result that breaks the reader's documented
// guarantees (Finding()).
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <typeinfo>

namespace ncslam::fuzz {

// Reports a finding and aborts (libFuzzer saves the input as a crash).
[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "==ncslam-fuzz== FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// A directory of this process for the input files, removed when the process exits normally.
class ScratchDir {
 public:
  static const std::filesystem::path& Path() {
    static const ScratchDir dir;
    return dir.path_;
  }

 private:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "ncslam_fuzz_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) Finding("cannot create the scratch directory");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path path_;
};

inline void WriteBytes(const std::filesystem::path& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) Finding("cannot write " + path.string());
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  WriteBytes(path, bytes.data(), bytes.size());
}

// Writes the fuzzer's bytes to ScratchDir/name and returns its path.
inline std::filesystem::path WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path path = ScratchDir::Path() / name;
  WriteBytes(path, data, size);
  return path;
}

// Runs read(). Returns true when it returned, false when it threw std::runtime_error (or a
// subclass) whose message contains `named` (the file or directory the reader must name); any
// other exception is a finding.
template <class Read>
bool ReadsOrFailsNaming(const std::string& named, Read&& read) {
  try {
    read();
    return true;
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    if (message.find(named) == std::string::npos) {
      Finding("the error does not name " + named + " (" + typeid(e).name() + "): " + message);
    }
    return false;
  } catch (const std::exception& e) {
    Finding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    Finding("an exception that is not a std::exception");
  }
}

}  // namespace ncslam::fuzz
