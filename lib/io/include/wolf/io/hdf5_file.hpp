#pragma once
// Minimal HDF5 (C API) writer and reader for WOLF's output files.
//
// Matrices are stored row-major as (rows x cols) float64 datasets, vectors as
// 1-D datasets, strings as variable-length UTF-8. Intermediate groups are
// created on demand. Every failure throws RunError naming the object.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace wolf {

class Hdf5Writer {
 public:
  // Creates (truncates) the file.
  explicit Hdf5Writer(const std::string& path);
  ~Hdf5Writer();
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void write_matrix(const std::string& path, const Eigen::MatrixXd& m);
  void write_vector(const std::string& path, const Eigen::VectorXd& v);
  void create_group(const std::string& path);
  // Attributes on an existing object ("/" for the file root).
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name,
                     const std::vector<std::string>& values);
  void close();
  // The datasets written so far, in order.
  const std::vector<std::string>& datasets() const { return datasets_; }

 private:
  std::int64_t file_ = -1;
  std::string path_;
  std::vector<std::string> datasets_;
};

class Hdf5Reader {
 public:
  explicit Hdf5Reader(const std::string& path);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool exists(const std::string& path) const;
  // Whether the existing object carries the attribute.
  bool has_attribute(const std::string& object, const std::string& name) const;
  Eigen::MatrixXd read_matrix(const std::string& path) const;  // 1-D reads as a column
  std::string string_attribute(const std::string& object, const std::string& name) const;
  std::int64_t int_attribute(const std::string& object, const std::string& name) const;
  double double_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> string_list_attribute(const std::string& object,
                                                 const std::string& name) const;

 private:
  std::int64_t file_ = -1;
  std::string path_;
};

// A result file written under a temporary name in the target's directory and
// renamed onto the target only by commit(), so a failed or killed run never
// leaves a file that looks complete. The temporary is removed otherwise, on
// SIGINT and SIGTERM too (install_interrupt_cleanup).
class AtomicOutputPath {
 public:
  explicit AtomicOutputPath(std::string target);
  ~AtomicOutputPath();
  AtomicOutputPath(const AtomicOutputPath&) = delete;
  AtomicOutputPath& operator=(const AtomicOutputPath&) = delete;

  const std::string& temporary() const { return temporary_; }
  const std::string& target() const { return target_; }
  void commit();

 private:
  std::string target_;
  std::string temporary_;
  bool committed_ = false;
};

// Throws InputError when `path` cannot take a result file: empty, a missing
// or unwritable directory, a directory, a device, pipe or socket (never
// replaced); without `force` also a symbolic link (replaced, not followed) or
// a read-only file.
void check_output_writable(const std::string& path, bool force = false);

// SIGINT and SIGTERM remove the temporary of the AtomicOutputPath being
// written (if any) and exit with 128 + the signal (130, 143).
void install_interrupt_cleanup();

}  // namespace wolf
