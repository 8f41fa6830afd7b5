#pragma once
// Binary checkpoint files: plain values and vectors of plain values, written and read in the
// machine's own byte order (a checkpoint restarts a run on the machine kind that wrote it).
// Every read checks for truncation and names the file.
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fluidbed::io {

class BinaryWriter {
 public:
  explicit BinaryWriter(const std::string& path) : out_(path, std::ios::binary), path_(path) {
    if (!out_) throw std::runtime_error("checkpoint: cannot open '" + path + "' for writing");
  }
  template <class T>
  void pod(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    out_.write(reinterpret_cast<const char*>(v.data()),
               static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void text(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void finish() {
    out_.flush();
    if (!out_) throw std::runtime_error("checkpoint: write to '" + path_ + "' failed");
  }

 private:
  std::ofstream out_;
  std::string path_;
};

class BinaryReader {
 public:
  explicit BinaryReader(const std::string& path) : in_(path, std::ios::binary), path_(path) {
    if (!in_) throw std::runtime_error("checkpoint: cannot open '" + path + "'");
  }
  template <class T>
  void pod(T& v) {
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    check();
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    v.resize(n);
    in_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    check();
  }
  void text(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    s.resize(n);
    in_.read(s.data(), static_cast<std::streamsize>(n));
    check();
  }
  const std::string& path() const { return path_; }

 private:
  void check() {
    if (!in_) throw std::runtime_error("checkpoint: '" + path_ + "' is truncated");
  }
  std::ifstream in_;
  std::string path_;
};

}  // namespace fluidbed::io
