#pragma once
// Thin RAII and typed read/write helpers over the HDF5 C API for the dataset format. Every
// failure throws; HDF5's own error printing is off while a Silence object lives.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dataset/grasp_file.h"

namespace trigrasp::dataset::internal {

/// Turns HDF5's automatic error printing off for this thread while it lives (restores it after).
class Silence {
 public:
  Silence();
  ~Silence();
  Silence(const Silence&) = delete;
  Silence& operator=(const Silence&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// The innermost messages of this thread's HDF5 error stack, "" when it is empty.
std::string LastHdf5Error();

/// An owned HDF5 identifier, closed with its type's close function.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { Reset(); }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  /// Closes now; returns false when the close failed (e.g. the final flush of a file).
  bool Reset();

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// Writer side: each throws std::runtime_error("cannot write '<path>': <object>: <reason>").
class Writer {
 public:
  Writer(std::string path, hid_t file) : path_(std::move(path)), file_(file) {}
  /// Creates a group; `track_order` keeps attribute creation order (for Attributes).
  Handle Group(hid_t parent, const std::string& name, bool track_order = false) const;
  void Strings(hid_t parent, const std::string& name, const std::vector<std::string>& values) const;
  /// A float64 dataset of shape `dims` (row-major `values`, size = product of dims).
  void Doubles(hid_t parent, const std::string& name, const std::vector<double>& values,
               const std::vector<hsize_t>& dims) const;
  void Int64s(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values) const;
  void Bools(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& values) const;
  void Attribute(hid_t object, const std::string& name, const AttributeValue& value) const;
  void Uint64Attribute(hid_t object, const std::string& name, std::uint64_t value) const;
  void Vector3Attribute(hid_t object, const std::string& name, const Eigen::Vector3d& value) const;
  void AllAttributes(hid_t object, const Attributes& values) const;

 private:
  [[noreturn]] void Fail(const std::string& what) const;
  hid_t Check(hid_t id, const std::string& what) const;
  /// Creates dataset `name` of shape `dims` and writes `data` (memory type `mem_type`) into it.
  void Dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
               const std::vector<hsize_t>& dims, const void* data) const;
  std::string path_;
  hid_t file_;
};

/// Reader side: each throws std::invalid_argument("'<path>': <object>: <reason>").
class Reader {
 public:
  Reader(std::string path, hid_t file) : path_(std::move(path)), file_(file) {}
  bool Exists(hid_t parent, const std::string& name) const;
  Handle Group(hid_t parent, const std::string& name) const;
  /// Reads a 1-D string dataset of `expected` rows (-1: any).
  std::vector<std::string> Strings(hid_t parent, const std::string& name, long expected) const;
  /// Reads a float64 dataset whose shape must be `dims` (dims[0] = -1: any rows); returns the
  /// values row-major and sets dims[0].
  std::vector<double> Doubles(hid_t parent, const std::string& name, std::vector<long>* dims) const;
  std::vector<std::int64_t> Int64s(hid_t parent, const std::string& name, long expected) const;
  std::vector<std::uint8_t> Bools(hid_t parent, const std::string& name, long expected) const;
  AttributeValue Attribute(hid_t object, const std::string& name) const;
  std::string StringAttribute(hid_t object, const std::string& name) const;
  double DoubleAttribute(hid_t object, const std::string& name) const;
  std::int64_t Int64Attribute(hid_t object, const std::string& name) const;
  std::uint64_t Uint64Attribute(hid_t object, const std::string& name) const;
  Eigen::Vector3d Vector3Attribute(hid_t object, const std::string& name) const;
  /// Every attribute of `object` in creation order.
  Attributes AllAttributes(hid_t object, const std::string& where) const;
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  hid_t Check(hid_t id, const std::string& what) const;
  /// Opens a dataset and checks its rank and extents (-1 = any) and type class.
  Handle OpenDataset(hid_t parent, const std::string& name, H5T_class_t type_class,
                     std::vector<long>* dims) const;
  /// Reads the whole dataset `set` (count elements of `mem_type`) into `out`.
  void ReadAll(hid_t set, hid_t mem_type, size_t count, void* out, const std::string& where) const;
  std::string path_;
  hid_t file_;
};

}  // namespace trigrasp::dataset::internal
