#include "wolf/io/hdf5_file.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "wolf/core/error.hpp"

namespace wolf {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Closes an HDF5 identifier with the matching close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw RunError("HDF5: " + what);
}

Handle intermediate_groups() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "link property list");
  return lcpl;
}

Handle string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

void write_dataset(hid_t file, const std::string& path, const double* data, int rank,
                   const hsize_t* dims) {
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  const Handle lcpl = intermediate_groups();
  Handle set(H5Dcreate2(file, path.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(), H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose);
  if (!set.valid()) throw RunError("HDF5: cannot create dataset " + path);
  const bool empty = dims[0] == 0 || (rank == 2 && dims[1] == 0);
  if (!empty)
    check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "cannot write dataset " + path);
}

Handle open_attribute_target(hid_t file, const std::string& object) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) throw RunError("HDF5: no object " + object);
  return obj;
}

void write_attribute(hid_t file, const std::string& object, const std::string& name, hid_t type,
                     hid_t space, const void* data) {
  const Handle obj = open_attribute_target(file, object);
  if (H5Aexists(obj.get(), name.c_str()) > 0) H5Adelete(obj.get(), name.c_str());
  Handle attr(H5Acreate2(obj.get(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) throw RunError("HDF5: cannot create attribute " + object + "@" + name);
  check(H5Awrite(attr.get(), type, data), "cannot write attribute " + object + "@" + name);
}

}  // namespace

Hdf5Writer::Hdf5Writer(const std::string& path) : path_(path) {
  silence_hdf5_errors();
  // The file is built in memory (core driver, no backing store) and written
  // out by close(): HDF5 1.10 never touches the disk, so a full disk is one
  // failed write() here, not a half-flushed file that HDF5's exit handler
  // then dereferences (H5F__close_cb crashed with ENOSPC).
  constexpr std::size_t kGrowth_bytes = std::size_t{1} << 20;
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  check(H5Pset_fapl_core(fapl.get(), kGrowth_bytes, /*backing_store=*/0), "core driver");
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (file_ < 0) throw RunError("HDF5: cannot create file " + path);
}

Hdf5Writer::~Hdf5Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

namespace {

// Writes `bytes` to `path` (created or truncated) and syncs it, so that a
// full disk or an I/O error is reported here rather than lost at close.
void write_file(const std::string& path, const std::vector<char>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot create " + path + ": " + std::strerror(errno));
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      throw RunError("cannot write " + path + ": " + std::strerror(error));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    throw RunError("cannot write " + path + ": " + std::strerror(error));
  }
  if (::close(fd) != 0) throw RunError("cannot write " + path + ": " + std::strerror(errno));
}

}  // namespace

void Hdf5Writer::close() {
  if (file_ < 0) return;
  const hid_t file = file_;
  file_ = -1;
  std::vector<char> image;
  const herr_t flushed = H5Fflush(file, H5F_SCOPE_GLOBAL);
  const ssize_t size = flushed < 0 ? -1 : H5Fget_file_image(file, nullptr, 0);
  if (size > 0) {
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file, image.data(), image.size()) != size) image.clear();
  }
  const herr_t closed = H5Fclose(file);
  if (closed < 0 || image.empty()) throw RunError("HDF5: cannot finish file " + path_);
  write_file(path_, image);
}

void Hdf5Writer::write_matrix(const std::string& path, const Eigen::MatrixXd& m) {
  const RowMajor row_major = m;
  const hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
  write_dataset(file_, path, row_major.data(), 2, dims);
  datasets_.push_back(path);
}

void Hdf5Writer::write_vector(const std::string& path, const Eigen::VectorXd& v) {
  const hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
  write_dataset(file_, path, v.data(), 1, dims);
  datasets_.push_back(path);
}

void Hdf5Writer::create_group(const std::string& path) {
  const Handle lcpl = intermediate_groups();
  Handle group(H5Gcreate2(file_, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.valid()) throw RunError("HDF5: cannot create group " + path);
}

void Hdf5Writer::set_attribute(const std::string& object, const std::string& name,
                               const std::string& value) {
  const Handle type = string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const char* data = value.c_str();
  write_attribute(file_, object, name, type.get(), space.get(), &data);
}

void Hdf5Writer::set_attribute(const std::string& object, const std::string& name,
                               std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(file_, object, name, H5T_NATIVE_INT64, space.get(), &value);
}

void Hdf5Writer::set_attribute(const std::string& object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(file_, object, name, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void Hdf5Writer::set_attribute(const std::string& object, const std::string& name,
                               const std::vector<std::string>& values) {
  const Handle type = string_type();
  const hsize_t dims[1] = {static_cast<hsize_t>(values.size())};
  // An empty list is an attribute with a null dataspace.
  Handle space(values.empty() ? H5Screate(H5S_NULL) : H5Screate_simple(1, dims, nullptr), H5Sclose);
  std::vector<const char*> data(values.empty() ? 1 : 0, "");
  for (const auto& v : values) data.push_back(v.c_str());
  write_attribute(file_, object, name, type.get(), space.get(), data.data());
}

Hdf5Reader::Hdf5Reader(const std::string& path) : path_(path) {
  silence_hdf5_errors();
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw RunError("HDF5: cannot open file " + path);
}

Hdf5Reader::~Hdf5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool Hdf5Reader::exists(const std::string& path) const {
  // Check every prefix: H5Lexists fails on a missing intermediate group.
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0;
}

bool Hdf5Reader::has_attribute(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

Eigen::MatrixXd Hdf5Reader::read_matrix(const std::string& path) const {
  Handle set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) throw RunError("HDF5: no dataset " + path + " in " + path_);
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > 2) throw RunError("HDF5: dataset " + path + " is not 1-D or 2-D");
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  RowMajor m(static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
  if (m.size() > 0)
    check(H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data()),
          "cannot read " + path);
  return m;
}

std::string Hdf5Reader::string_attribute(const std::string& object, const std::string& name) const {
  const auto values = string_list_attribute(object, name);
  if (values.size() != 1) throw RunError("HDF5: attribute " + object + "@" + name + " not scalar");
  return values.front();
}

std::vector<std::string> Hdf5Reader::string_list_attribute(const std::string& object,
                                                           const std::string& name) const {
  Handle attr(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.valid()) throw RunError("HDF5: no attribute " + object + "@" + name);
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count <= 0) return {};
  const Handle type = string_type();
  std::vector<char*> data(static_cast<std::size_t>(count), nullptr);
  check(H5Aread(attr.get(), type.get(), data.data()), "cannot read attribute " + name);
  std::vector<std::string> values;
  for (char* s : data) values.emplace_back(s ? s : "");
  H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, data.data());
  return values;
}

namespace {

template <class T>
T read_scalar_attribute(hid_t file, const std::string& object, const std::string& name,
                        hid_t type) {
  Handle attr(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.valid()) throw RunError("HDF5: no attribute " + object + "@" + name);
  T value{};
  check(H5Aread(attr.get(), type, &value), "cannot read attribute " + name);
  return value;
}

}  // namespace

std::int64_t Hdf5Reader::int_attribute(const std::string& object, const std::string& name) const {
  return read_scalar_attribute<std::int64_t>(file_, object, name, H5T_NATIVE_INT64);
}

double Hdf5Reader::double_attribute(const std::string& object, const std::string& name) const {
  return read_scalar_attribute<double>(file_, object, name, H5T_NATIVE_DOUBLE);
}

namespace {

// The temporary a signal handler removes: a fixed buffer, written only while
// no temporary is active (the handler reads it only while one is).
char g_temporary[4096];
volatile std::sig_atomic_t g_temporary_active = 0;

extern "C" void remove_temporary_and_exit(int signal) {
  if (g_temporary_active) ::unlink(g_temporary);
  ::_exit(128 + signal);
}

}  // namespace

void install_interrupt_cleanup() {
  struct sigaction action {};
  action.sa_handler = remove_temporary_and_exit;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

AtomicOutputPath::AtomicOutputPath(std::string target) : target_(std::move(target)) {
  temporary_ = target_ + ".tmp." + std::to_string(::getpid());
  g_temporary_active = 0;
  if (temporary_.size() < sizeof g_temporary) {
    std::memcpy(g_temporary, temporary_.c_str(), temporary_.size() + 1);
    g_temporary_active = 1;
  }
}

AtomicOutputPath::~AtomicOutputPath() {
  g_temporary_active = 0;
  if (!committed_) std::remove(temporary_.c_str());
}

void AtomicOutputPath::commit() {
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw RunError("cannot rename " + temporary_ + " to " + target_ + ": " + ec.message());
  committed_ = true;
  g_temporary_active = 0;
}

void check_output_writable(const std::string& path, bool force) {
  namespace fs = std::filesystem;
  auto refuse = [&](const std::string& why) { throw InputError({{path, 0, 0, "", why}}); };
  if (path.empty()) refuse("output path is empty");
  const fs::path target(path);
  if (target.filename().empty()) refuse("output path names a directory");
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) refuse("output directory '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    refuse("output directory '" + dir.string() + "' is not writable");
  const fs::file_status status = fs::symlink_status(target, ec);
  if (ec || !fs::exists(status)) return;
  if (fs::is_directory(status)) refuse("output path is a directory");
  if (fs::is_symlink(status)) {
    if (!force)
      refuse("output path is a symbolic link (--force replaces the link, not its target)");
    return;
  }
  if (!fs::is_regular_file(status))
    refuse("output path exists and is not a regular file (a device, pipe or socket): refused");
  // Read-only by its mode (root's access() would say writable).
  const fs::perms write = fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
  if (!force &&
      ((status.permissions() & write) == fs::perms::none || ::access(target.c_str(), W_OK) != 0))
    refuse("output file exists and is read-only (--force replaces it)");
}

}  // namespace wolf
