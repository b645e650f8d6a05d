#pragma once
/// One VTK XML UnstructuredGrid file (.vtu): points, cells of one kind, and
/// named point and cell arrays, written in the encoding ParaView reads
/// fastest: appended raw binary, optionally zlib-compressed in blocks
/// (vtkZLibDataCompressor, UInt64 headers), or ASCII for reading by eye.
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace linkfem {

enum class VtkEncoding { Ascii, Raw, Zlib };

class VtuFile {
 public:
  enum Section { Points, PointData, CellData };

  explicit VtuFile(VtkEncoding encoding) : encoding_(encoding) {}

  /// Add an array (the data must live until write()). Points: one array of 3
  /// components; cells: set with cells().
  template <class T>
  void add(Section where, const std::string& name, int components, std::span<const T> data) {
    static_assert(std::is_arithmetic_v<T>);
    arrays_.push_back({where, name, type_name<T>(), components, reinterpret_cast<const unsigned char*>(data.data()),
                       data.size() * sizeof(T), sizeof(T), std::is_floating_point_v<T>, std::is_signed_v<T>});
  }
  /// Cells of one VTK cell type, each with `per_cell` consecutive points (0, 1, …).
  void cells(std::size_t n_points, std::size_t n_cells, int per_cell, std::uint8_t vtk_type);

  /// Write the file; throws std::runtime_error when it cannot.
  void write(const std::string& path) const;

 private:
  struct Array {
    Section where;
    std::string name;
    const char* type;
    int components;
    const unsigned char* bytes;
    std::size_t size, item;
    bool floating, is_signed;
  };
  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, float>) return "Float32";
    else if constexpr (std::is_same_v<T, double>) return "Float64";
    else if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
    else if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
    else if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
    else static_assert(sizeof(T) == 0, "unsupported VTK array type");
  }

  VtkEncoding encoding_;
  std::vector<Array> arrays_;
  std::size_t n_points_ = 0, n_cells_ = 0;
  std::vector<std::int64_t> connectivity_, offsets_;
  std::vector<std::uint8_t> types_;
};

}  // namespace linkfem
