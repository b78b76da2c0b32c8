#include "dataset/internal/hdf5_io.h"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>

namespace trigrasp::dataset::internal {
namespace {

// Name of `parent` in its file ("/grasps") joined with `name`, for messages.
std::string ObjectPath(hid_t parent, const std::string& name) {
  char buf[512];
  const ssize_t n = H5Iget_name(parent, buf, sizeof(buf));
  std::string base = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  if (name.empty()) return base.empty() ? "/" : base;
  if (base.empty() || base == "/") return "/" + name;
  return base + "/" + name;
}

// Variable-length UTF-8 string type (memory and file).
Handle StringType() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

// h5py's boolean: an int8 enum {FALSE = 0, TRUE = 1}.
Handle BoolType() {
  Handle t(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose);
  const std::int8_t f = 0, tr = 1;
  H5Tenum_insert(t.get(), "FALSE", &f);
  H5Tenum_insert(t.get(), "TRUE", &tr);
  return t;
}

Handle SimpleSpace(const std::vector<hsize_t>& dims) {
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
}

herr_t CollectInnermost(unsigned n, const H5E_error2_t* err, void* client) {
  auto* out = static_cast<std::string*>(client);
  if (n == 0 && err->desc != nullptr) *out = err->desc;
  return 0;
}

bool IsBoolEnum(hid_t type) {
  if (H5Tget_class(type) != H5T_ENUM || H5Tget_nmembers(type) != 2) return false;
  for (unsigned i = 0; i < 2; ++i) {
    char* name = H5Tget_member_name(type, i);
    if (name == nullptr) return false;
    const std::string s(name);
    H5free_memory(name);
    if (s != "FALSE" && s != "TRUE") return false;
  }
  return true;
}

}  // namespace

Silence::Silence() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Silence::~Silence() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

std::string LastHdf5Error() {
  std::string innermost;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, CollectInnermost, &innermost);
  return innermost;
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = -1;
  }
  return *this;
}

bool Handle::Reset() {
  bool ok = true;
  if (id_ >= 0 && close_ != nullptr) ok = close_(id_) >= 0;
  id_ = -1;
  return ok;
}

// ---- Writer ----

void Writer::Fail(const std::string& what) const {
  const std::string reason = LastHdf5Error();
  throw std::runtime_error("cannot write '" + path_ + "': " + what +
                           (reason.empty() ? "" : ": " + reason));
}

hid_t Writer::Check(hid_t id, const std::string& what) const {
  if (id < 0) Fail(what);
  return id;
}

Handle Writer::Group(hid_t parent, const std::string& name, bool track_order) const {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  if (track_order) {
    H5Pset_attr_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  }
  const std::string where = ObjectPath(parent, name);
  return Handle(
      Check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), where),
      H5Gclose);
}

void Writer::Dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                     const std::vector<hsize_t>& dims, const void* data) const {
  const std::string where = ObjectPath(parent, name);
  Handle space = SimpleSpace(dims);
  Handle set(Check(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                              H5P_DEFAULT, H5P_DEFAULT),
                   where),
             H5Dclose);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  if (n == 0) return;  // an empty dataset has nothing to write
  if (H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) Fail(where);
}

void Writer::Strings(hid_t parent, const std::string& name,
                     const std::vector<std::string>& values) const {
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  Handle type = StringType();
  Dataset(parent, name, type.get(), type.get(), {values.size()}, ptrs.data());
}

void Writer::Doubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                     const std::vector<hsize_t>& dims) const {
  Dataset(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, values.data());
}

void Writer::Int64s(hid_t parent, const std::string& name,
                    const std::vector<std::int64_t>& values) const {
  Dataset(parent, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {values.size()}, values.data());
}

void Writer::Bools(hid_t parent, const std::string& name,
                   const std::vector<std::uint8_t>& values) const {
  const std::vector<std::int8_t> v(values.begin(), values.end());
  Handle type = BoolType();
  Dataset(parent, name, type.get(), type.get(), {values.size()}, v.data());
}

void Writer::Attribute(hid_t object, const std::string& name, const AttributeValue& value) const {
  const std::string where = ObjectPath(object, "") + " attribute " + name;
  Handle scalar(H5Screate(H5S_SCALAR), H5Sclose);
  auto write = [&](hid_t file_type, hid_t mem_type, const void* data) {
    Handle a(
        Check(H5Acreate2(object, name.c_str(), file_type, scalar.get(), H5P_DEFAULT, H5P_DEFAULT),
              where),
        H5Aclose);
    if (H5Awrite(a.get(), mem_type, data) < 0) Fail(where);
  };
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          Handle t = BoolType();
          const std::int8_t b = v ? 1 : 0;
          write(t.get(), t.get(), &b);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          write(H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
        } else if constexpr (std::is_same_v<T, double>) {
          write(H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
        } else {
          Handle t = StringType();
          const char* p = v.c_str();
          write(t.get(), t.get(), &p);
        }
      },
      value);
}

void Writer::Uint64Attribute(hid_t object, const std::string& name, std::uint64_t value) const {
  const std::string where = ObjectPath(object, "") + " attribute " + name;
  Handle scalar(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(
      Check(H5Acreate2(object, name.c_str(), H5T_STD_U64LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT),
            where),
      H5Aclose);
  if (H5Awrite(a.get(), H5T_NATIVE_UINT64, &value) < 0) Fail(where);
}

void Writer::Vector3Attribute(hid_t object, const std::string& name,
                              const Eigen::Vector3d& value) const {
  const std::string where = ObjectPath(object, "") + " attribute " + name;
  Handle space = SimpleSpace({3});
  Handle a(
      Check(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            where),
      H5Aclose);
  if (H5Awrite(a.get(), H5T_NATIVE_DOUBLE, value.data()) < 0) Fail(where);
}

void Writer::AllAttributes(hid_t object, const Attributes& values) const {
  for (const auto& [name, value] : values) Attribute(object, name, value);
}

// ---- Reader ----

void Reader::Fail(const std::string& what) const {
  const std::string reason = LastHdf5Error();
  throw std::invalid_argument("'" + path_ + "': " + what + (reason.empty() ? "" : ": " + reason));
}

hid_t Reader::Check(hid_t id, const std::string& what) const {
  if (id < 0) Fail(what);
  return id;
}

bool Reader::Exists(hid_t parent, const std::string& name) const {
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

Handle Reader::Group(hid_t parent, const std::string& name) const {
  const std::string where = ObjectPath(parent, name);
  if (!Exists(parent, name)) Fail(where + " is missing");
  return Handle(Check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), where), H5Gclose);
}

Handle Reader::OpenDataset(hid_t parent, const std::string& name, H5T_class_t type_class,
                           std::vector<long>* dims) const {
  const std::string where = ObjectPath(parent, name);
  if (!Exists(parent, name)) Fail(where + " is missing");
  Handle set(Check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), where), H5Dclose);
  Handle type(Check(H5Dget_type(set.get()), where), H5Tclose);
  if (H5Tget_class(type.get()) != type_class) Fail(where + ": unexpected element type");
  Handle space(Check(H5Dget_space(set.get()), where), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != static_cast<int>(dims->size())) {
    Fail(where + ": rank " + std::to_string(rank) + ", expected " + std::to_string(dims->size()));
  }
  std::vector<hsize_t> got(dims->size());
  H5Sget_simple_extent_dims(space.get(), got.data(), nullptr);
  for (size_t i = 0; i < got.size(); ++i) {
    const long g = static_cast<long>(got[i]);
    if ((*dims)[i] >= 0 && (*dims)[i] != g) {
      Fail(where + ": extent " + std::to_string(g) + " in dimension " + std::to_string(i) +
           ", expected " + std::to_string((*dims)[i]));
    }
    (*dims)[i] = g;
  }
  return set;
}

std::vector<std::string> Reader::Strings(hid_t parent, const std::string& name,
                                         long expected) const {
  std::vector<long> dims{expected};
  Handle set = OpenDataset(parent, name, H5T_STRING, &dims);
  const std::string where = ObjectPath(parent, name);
  Handle file_type(H5Dget_type(set.get()), H5Tclose);
  if (H5Tis_variable_str(file_type.get()) <= 0) Fail(where + ": not variable-length strings");
  std::vector<std::string> out;
  if (dims[0] == 0) return out;
  Handle type = StringType();
  std::vector<char*> ptrs(static_cast<size_t>(dims[0]), nullptr);
  if (H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) Fail(where);
  out.reserve(ptrs.size());
  for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, ptrs.data());
  return out;
}

void Reader::ReadAll(hid_t set, hid_t mem_type, size_t count, void* out,
                     const std::string& where) const {
  if (count > 0 && H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) Fail(where);
}

std::vector<double> Reader::Doubles(hid_t parent, const std::string& name,
                                    std::vector<long>* dims) const {
  Handle set = OpenDataset(parent, name, H5T_FLOAT, dims);
  long n = 1;
  for (long d : *dims) n *= d;
  std::vector<double> out(static_cast<size_t>(n));
  ReadAll(set.get(), H5T_NATIVE_DOUBLE, out.size(), out.data(), ObjectPath(parent, name));
  return out;
}

std::vector<std::int64_t> Reader::Int64s(hid_t parent, const std::string& name,
                                         long expected) const {
  std::vector<long> dims{expected};
  Handle set = OpenDataset(parent, name, H5T_INTEGER, &dims);
  std::vector<std::int64_t> out(static_cast<size_t>(dims[0]));
  ReadAll(set.get(), H5T_NATIVE_INT64, out.size(), out.data(), ObjectPath(parent, name));
  return out;
}

std::vector<std::uint8_t> Reader::Bools(hid_t parent, const std::string& name,
                                        long expected) const {
  std::vector<long> dims{expected};
  Handle set = OpenDataset(parent, name, H5T_ENUM, &dims);
  const std::string where = ObjectPath(parent, name);
  Handle file_type(H5Dget_type(set.get()), H5Tclose);
  if (!IsBoolEnum(file_type.get())) Fail(where + ": not a boolean enum");
  std::vector<std::int8_t> raw(static_cast<size_t>(dims[0]));
  Handle type = BoolType();
  ReadAll(set.get(), type.get(), raw.size(), raw.data(), where);
  return std::vector<std::uint8_t>(raw.begin(), raw.end());
}

AttributeValue Reader::Attribute(hid_t object, const std::string& name) const {
  const std::string where = ObjectPath(object, "") + " attribute " + name;
  if (H5Aexists(object, name.c_str()) <= 0) Fail(where + " is missing");
  Handle a(Check(H5Aopen(object, name.c_str(), H5P_DEFAULT), where), H5Aclose);
  Handle space(Check(H5Aget_space(a.get()), where), H5Sclose);
  if (H5Sget_simple_extent_type(space.get()) != H5S_SCALAR) Fail(where + ": not a scalar");
  Handle type(Check(H5Aget_type(a.get()), where), H5Tclose);
  switch (H5Tget_class(type.get())) {
    case H5T_INTEGER: {
      if (H5Tget_sign(type.get()) == H5T_SGN_NONE && H5Tget_size(type.get()) >= 8) {
        Fail(where + ": unsigned 64-bit, expected a signed integer");
      }
      std::int64_t v = 0;
      if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) Fail(where);
      return v;
    }
    case H5T_FLOAT: {
      double v = 0;
      if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) Fail(where);
      return v;
    }
    case H5T_ENUM: {
      if (!IsBoolEnum(type.get())) Fail(where + ": an enum other than bool");
      Handle bt = BoolType();
      std::int8_t v = 0;
      if (H5Aread(a.get(), bt.get(), &v) < 0) Fail(where);
      return v != 0;
    }
    case H5T_STRING: {
      if (H5Tis_variable_str(type.get()) > 0) {
        Handle st = StringType();
        char* p = nullptr;
        if (H5Aread(a.get(), st.get(), &p) < 0) Fail(where);
        std::string s = p != nullptr ? p : "";
        H5free_memory(p);
        return s;
      }
      // Fixed-length (e.g. written by other tools): read the bytes, drop padding.
      std::string s(H5Tget_size(type.get()), '\0');
      if (H5Aread(a.get(), type.get(), s.data()) < 0) Fail(where);
      s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
      return s;
    }
    default:
      Fail(where + ": unsupported type");
  }
}

std::string Reader::StringAttribute(hid_t object, const std::string& name) const {
  AttributeValue v = Attribute(object, name);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  Fail(ObjectPath(object, "") + " attribute " + name + ": not a string");
}

double Reader::DoubleAttribute(hid_t object, const std::string& name) const {
  AttributeValue v = Attribute(object, name);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  Fail(ObjectPath(object, "") + " attribute " + name + ": not a float");
}

std::int64_t Reader::Int64Attribute(hid_t object, const std::string& name) const {
  AttributeValue v = Attribute(object, name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  Fail(ObjectPath(object, "") + " attribute " + name + ": not an integer");
}

std::uint64_t Reader::Uint64Attribute(hid_t object, const std::string& name) const {
  const std::string where = ObjectPath(object, "") + " attribute " + name;
  if (H5Aexists(object, name.c_str()) <= 0) Fail(where + " is missing");
  Handle a(Check(H5Aopen(object, name.c_str(), H5P_DEFAULT), where), H5Aclose);
  Handle type(Check(H5Aget_type(a.get()), where), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) Fail(where + ": not an integer");
  std::uint64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_UINT64, &v) < 0) Fail(where);
  return v;
}

Eigen::Vector3d Reader::Vector3Attribute(hid_t object, const std::string& name) const {
  const std::string where = ObjectPath(object, "") + " attribute " + name;
  if (H5Aexists(object, name.c_str()) <= 0) Fail(where + " is missing");
  Handle a(Check(H5Aopen(object, name.c_str(), H5P_DEFAULT), where), H5Aclose);
  Handle space(Check(H5Aget_space(a.get()), where), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 3) Fail(where + ": expected 3 values");
  Eigen::Vector3d v;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) < 0) Fail(where);
  return v;
}

namespace {
herr_t CollectName(hid_t, const char* name, const H5A_info_t*, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}
}  // namespace

Attributes Reader::AllAttributes(hid_t object, const std::string& where) const {
  std::vector<std::string> names;
  hsize_t idx = 0;
  // Creation order where the writer tracked it (this format always does), else name order.
  if (H5Aiterate2(object, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, CollectName, &names) < 0) {
    names.clear();
    idx = 0;
    if (H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &idx, CollectName, &names) < 0) {
      Fail(where + ": cannot list attributes");
    }
  }
  Attributes out;
  out.reserve(names.size());
  for (const std::string& n : names) out.emplace_back(n, Attribute(object, n));
  return out;
}

}  // namespace trigrasp::dataset::internal
