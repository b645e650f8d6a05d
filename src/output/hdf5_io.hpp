#pragma once
/// Small wrappers of the HDF5 C API shared by the results file and the
/// checkpoint: collective files with the MPI-IO driver, row blocks of 1-D and
/// 2-D datasets written collectively (each rank its own rows), attributes, and
/// the StepResult fields (results/step_result.hpp) as attributes of a group.
#include <hdf5.h>
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/history.hpp"
#include "model/model.hpp"
#include "results/step_result.hpp"
#include "util/rank_prefix.hpp"

namespace linkfem::h5 {

inline hid_t check(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
  return id;
}

template <class T>
hid_t h5type();
template <>
inline hid_t h5type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t h5type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t h5type<std::int8_t>() {
  return H5T_NATIVE_INT8;
}

/// Collective create of a file with the MPI-IO driver.
inline hid_t create_file(const std::string& path, MPI_Comm comm) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // we report failures ourselves
  const hid_t fapl = check(H5Pcreate(H5P_FILE_ACCESS), "property list");
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  // The 1.8 format stores attributes over 64 KiB (a long deck text) densely.
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (f < 0) throw std::runtime_error("HDF5: cannot create '" + path + "'");
  return f;
}

inline hid_t open_file(const std::string& path, MPI_Comm comm, unsigned mode) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = check(H5Pcreate(H5P_FILE_ACCESS), "property list");
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  const hid_t f = H5Fopen(path.c_str(), mode, fapl);
  H5Pclose(fapl);
  return f;
}

/// `cols` of a 1-D dataset (a 2-D one may have 0 columns: links without history).
inline constexpr hsize_t kOneD = ~hsize_t(0);

/// Collective: a rows × cols dataset (1-D when cols == kOneD); this rank writes
/// rows [row0, row0 + nrows) from `data` (row-major).
template <class T>
void write_rows(hid_t loc, const char* name, hsize_t rows, hsize_t cols, hsize_t row0, hsize_t nrows,
                const T* data) {
  const int nd = cols == kOneD ? 1 : 2;
  if (cols == kOneD) cols = 1;
  const hsize_t dims[2] = {rows, cols}, start[2] = {row0, 0}, count[2] = {nrows, cols};
  const hid_t space = check(H5Screate_simple(nd, dims, nullptr), "dataspace");
  const hid_t dset =
      check(H5Dcreate2(loc, name, h5type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
  const hid_t mem = check(H5Screate_simple(nd, count, nullptr), "dataspace");
  if (nrows == 0 || cols == 0) {
    H5Sselect_none(space);
    H5Sselect_none(mem);
  } else {
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  }
  const hid_t dxpl = check(H5Pcreate(H5P_DATASET_XFER), "transfer list");
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  // An empty dataset (no links, or links without history) has nothing to write;
  // the test is the same on all ranks, so the collective call stays matched.
  const herr_t e = rows * cols == 0 ? 0 : H5Dwrite(dset, h5type<T>(), mem, space, dxpl, data);
  H5Pclose(dxpl);
  H5Sclose(mem);
  H5Dclose(dset);
  H5Sclose(space);
  if (e < 0) throw std::runtime_error(std::string("HDF5: writing ") + name + " failed");
}

/// Read a whole dataset (every rank, independently); `cols` gets the second
/// dimension (1 for a 1-D dataset).
/// Rows and columns of a dataset (columns 1 for a 1-D one).
inline void dataset_shape(hid_t loc, const char* name, hsize_t* rows, hsize_t* cols = nullptr) {
  const hid_t dset = H5Dopen2(loc, name, H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error(std::string("HDF5: no dataset ") + name);
  const hid_t space = H5Dget_space(dset);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(dset);
  *rows = dims[0];
  if (cols) *cols = dims[1];
}

/// Rows [first, first + n) of a 1-D or 2-D dataset (independent read).
template <class T>
std::vector<T> read_rows(hid_t loc, const char* name, hsize_t first, hsize_t n) {
  const hid_t dset = H5Dopen2(loc, name, H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error(std::string("HDF5: no dataset ") + name);
  const hid_t space = H5Dget_space(dset);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (first + n > dims[0]) {
    H5Sclose(space);
    H5Dclose(dset);
    throw std::runtime_error(std::string("HDF5: ") + name + " has fewer rows than expected");
  }
  std::vector<T> v(n * dims[1]);
  const hsize_t start[2] = {first, 0}, count[2] = {n, dims[1]};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(rank, count, nullptr);
  const herr_t e = v.empty() ? 0 : H5Dread(dset, h5type<T>(), mem, space, H5P_DEFAULT, v.data());
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(dset);
  if (e < 0) throw std::runtime_error(std::string("HDF5: reading ") + name + " failed");
  return v;
}

/// A whole dataset (rows × columns, row-major); its shape in rows and cols.
template <class T>
std::vector<T> read_all(hid_t loc, const char* name, hsize_t* rows = nullptr, hsize_t* cols = nullptr) {
  hsize_t r = 0, c = 1;
  dataset_shape(loc, name, &r, &c);
  if (rows) *rows = r;
  if (cols) *cols = c;
  return read_rows<T>(loc, name, 0, r);
}

template <class T>
void write_attr(hid_t loc, const char* name, const T* v, hsize_t n) {
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  const hid_t space = check(H5Screate_simple(1, &n, nullptr), "dataspace");
  const hid_t a = check(H5Acreate2(loc, name, h5type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), name);
  H5Awrite(a, h5type<T>(), v);
  H5Aclose(a);
  H5Sclose(space);
}
inline void write_attr(hid_t loc, const char* name, double v) {
  write_attr(loc, name, &v, 1);
}
inline void write_attr(hid_t loc, const char* name, long v) {
  const std::int64_t w = v;
  write_attr(loc, name, &w, 1);
}
inline void write_attr(hid_t loc, const char* name, const std::string& s) {
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<size_t>(1, s.size()));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = check(H5Acreate2(loc, name, t, space, H5P_DEFAULT, H5P_DEFAULT), name);
  const std::string buf = s.empty() ? std::string(1, '\0') : s;
  H5Awrite(a, t, buf.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(t);
}

template <class T>
std::vector<T> read_attr(hid_t loc, const char* name) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error(std::string("HDF5: no attribute ") + name);
  const hid_t space = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> v(size_t(std::max<hssize_t>(n, 0)));
  H5Aread(a, h5type<T>(), v.data());
  H5Sclose(space);
  H5Aclose(a);
  return v;
}

inline std::string read_string_attr(hid_t loc, const char* name) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error(std::string("HDF5: no attribute ") + name);
  const hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  s.resize(std::strlen(s.c_str()));
  return s;
}

inline hid_t make_group(hid_t loc, const char* name) {
  return check(H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
}

/// The largest number of history variables of any material.
inline hsize_t history_columns(const Model& m) {
  size_t h = 0;
  for (const auto& [id, slot] : m.materials) h = std::max(h, slot.material->history_size());
  return hsize_t(h);
}

/// This rank's first row among all links (links are stored in rank order).
inline hsize_t link_offset(const Model& m, hsize_t* total) {
  long n = long(m.links.size()), tot = 0;
  const long off = sum_over_lower_ranks(n, m.comm);
  MPI_Allreduce(&n, &tot, 1, MPI_LONG, MPI_SUM, m.comm);
  *total = hsize_t(tot);
  return hsize_t(off);
}


/// Committed history of this rank's links (or the one committed a step
/// before), padded to `cols` columns with 0.
inline std::vector<double> history_rows(const Model& m, const HistoryStore& h, hsize_t cols, bool previous = false) {
  std::vector<double> out(m.links.size() * cols, 0.0);
  for (size_t l = 0; l < m.links.size(); ++l) {
    const double* c = previous ? h.previous(l) : h.committed(l);
    std::copy(c, c + h.size(l), out.begin() + long(l * cols));
  }
  return out;
}

/// Every field of `r` as an attribute of `loc`, named as in the field table.
inline void write_step_attrs(hid_t loc, const StepResult& r) {
  for (const auto& f : step_fields()) {
    double v[6];
    for (int c = 0; c < f.components; ++c) v[c] = f.get(r, c);
    write_attr(loc, f.name, v, hsize_t(f.components));
  }
}

/// The fields of a StepResult from the attributes of `loc`; throws
/// std::runtime_error naming the first one that is missing or of another size.
inline StepResult read_step_attrs(hid_t loc) {
  StepResult r;
  for (const auto& f : step_fields()) {
    const std::vector<double> v = read_attr<double>(loc, f.name);
    if (v.size() != size_t(f.components))
      throw std::runtime_error(std::string("HDF5: attribute ") + f.name + " has " + std::to_string(v.size()) +
                               " values, expected " + std::to_string(f.components));
    for (int c = 0; c < f.components; ++c) f.set(r, c, v[size_t(c)]);
  }
  return r;
}

}  // namespace linkfem::h5
