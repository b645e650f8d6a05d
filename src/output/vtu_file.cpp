#include "output/vtu_file.hpp"

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace linkfem {

namespace {

/// zlib blocks of this many uncompressed bytes (VTK's own default is 32 KiB).
constexpr std::size_t kBlock = 1 << 16;

/// The appended-data record of one array: a UInt64 byte count and the bytes
/// (Raw), or the block header {blocks, block size, last block size,
/// compressed sizes…} and the compressed blocks (Zlib).
std::string encode(const unsigned char* bytes, std::size_t size, VtkEncoding enc) {
  std::string out;
  auto put64 = [&](std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); };
  if (enc == VtkEncoding::Raw) {
    put64(size);
    out.append(reinterpret_cast<const char*>(bytes), size);
    return out;
  }
  const std::size_t nb = (size + kBlock - 1) / kBlock;
  put64(nb);
  put64(kBlock);
  put64(nb == 0 ? 0 : size - (nb - 1) * kBlock);
  const std::size_t sizes_at = out.size();
  out.append(8 * nb, '\0');
  std::vector<Bytef> buf(compressBound(kBlock));
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t n = std::min(kBlock, size - b * kBlock);
    uLongf len = uLongf(buf.size());
    // Level 1: doubles of a solution compress little, zeros (intact links) a
    // lot, and both at the speed of the disk.
    if (compress2(buf.data(), &len, bytes + b * kBlock, uLong(n), 1) != Z_OK)
      throw std::runtime_error("VTK: zlib compression failed");
    const std::uint64_t l = len;
    std::memcpy(out.data() + sizes_at + 8 * b, &l, 8);
    out.append(reinterpret_cast<const char*>(buf.data()), len);
  }
  return out;
}

void ascii_values(std::FILE* f, const unsigned char* p, std::size_t size, std::size_t item, bool floating,
                  bool is_signed, int per_line) {
  const std::size_t n = size / item;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* v = p + i * item;
    if (floating && item == 8) std::fprintf(f, "%.17g", *reinterpret_cast<const double*>(v));
    else if (floating) std::fprintf(f, "%.9g", double(*reinterpret_cast<const float*>(v)));
    else if (item == 8) std::fprintf(f, "%lld", static_cast<long long>(*reinterpret_cast<const std::int64_t*>(v)));
    else if (item == 4) std::fprintf(f, "%d", *reinterpret_cast<const std::int32_t*>(v));
    else std::fprintf(f, "%d", is_signed ? int(*reinterpret_cast<const std::int8_t*>(v)) : int(*v));
    std::fputc((i + 1) % std::size_t(per_line) == 0 ? '\n' : ' ', f);
  }
}

}  // namespace

void VtuFile::cells(std::size_t n_points, std::size_t n_cells, int per_cell, std::uint8_t vtk_type) {
  n_points_ = n_points;
  n_cells_ = n_cells;
  connectivity_.resize(n_cells * std::size_t(per_cell));
  for (std::size_t i = 0; i < connectivity_.size(); ++i) connectivity_[i] = std::int64_t(i);
  offsets_.resize(n_cells);
  for (std::size_t c = 0; c < n_cells; ++c) offsets_[c] = std::int64_t((c + 1) * std::size_t(per_cell));
  types_.assign(n_cells, vtk_type);
}

void VtuFile::write(const std::string& path) const {
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot write '" + path + "'");
  std::FILE* f = file.get();
  const bool ascii = encoding_ == VtkEncoding::Ascii;
  std::fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                  "byte_order=\"LittleEndian\" header_type=\"UInt64\"%s>\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n",
               encoding_ == VtkEncoding::Zlib ? " compressor=\"vtkZLibDataCompressor\"" : "", n_points_, n_cells_);
  std::vector<Array> all = arrays_;
  auto cell_array = [](const char* name, const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    return Array{Points, name, type_name<T>(), 1, reinterpret_cast<const unsigned char*>(v.data()),
                 v.size() * sizeof(T), sizeof(T), false, std::is_signed_v<T>};
  };
  std::vector<Array> cells = {cell_array("connectivity", connectivity_), cell_array("offsets", offsets_),
                              cell_array("types", types_)};
  std::vector<std::string> appended;
  std::size_t offset = 0;
  auto header = [&](const Array& a) {
    std::fprintf(f, "<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" ", a.type, a.name.c_str(),
                 a.components);
    if (ascii) {
      std::fputs("format=\"ascii\">\n", f);
      ascii_values(f, a.bytes, a.size, a.item, a.floating, a.is_signed, a.components);
      std::fputs("</DataArray>\n", f);
      return;
    }
    std::fprintf(f, "format=\"appended\" offset=\"%zu\"/>\n", offset);
    appended.push_back(encode(a.bytes, a.size, encoding_));
    offset += appended.back().size();
  };
  const char* open[] = {"<Points>\n", "<PointData>\n", "<CellData>\n"};
  const char* close[] = {"</Points>\n", "</PointData>\n", "</CellData>\n"};
  for (int s : {Points, PointData, CellData}) {
    std::fputs(open[s], f);
    for (const Array& a : all)
      if (a.where == s) header(a);
    std::fputs(close[s], f);
  }
  std::fputs("<Cells>\n", f);
  for (const Array& a : cells) header(a);
  std::fputs("</Cells>\n</Piece>\n</UnstructuredGrid>\n", f);
  if (!ascii) {
    std::fputs("<AppendedData encoding=\"raw\">\n_", f);
    for (const auto& a : appended) std::fwrite(a.data(), 1, a.size(), f);
    std::fputs("\n</AppendedData>\n", f);
  }
  std::fputs("</VTKFile>\n", f);
  if (std::ferror(f)) throw std::runtime_error("writing '" + path + "' failed");
}

}  // namespace linkfem
