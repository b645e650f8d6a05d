#include "output/xdmf_writer.hpp"

#include <stdexcept>

namespace linkfem {

namespace {

const char* const kHead =
    "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    "<Grid Name=\"LinkFEM\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
const char* const kTail = "</Grid>\n</Domain>\n</Xdmf>\n";

std::string dims(long rows, long cols) { return cols > 0 ? std::to_string(rows) + " " + std::to_string(cols) : std::to_string(rows); }

/// A whole dataset of results.h5.
std::string item(const std::string& h5, const std::string& dataset, long rows, long cols, const char* type = "Float",
                 int precision = 8) {
  return "<DataItem Dimensions=\"" + dims(rows, cols) + "\" NumberType=\"" + type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + dataset + "</DataItem>";
}

/// Column `col` of a rows × cols float64 dataset, as a one-dimensional hyperslab
/// (stride cols) of the dataset seen flat: libXdmf3, behind ParaView's Xdmf3
/// readers, takes the first index of a 2-D hyperslab as the fastest varying
/// and would read other values of a row-major HDF5 dataset; 1-D is unambiguous.
std::string column(const std::string& h5, const std::string& dataset, long rows, long cols, long col) {
  return "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" + dims(rows, 0) + "\" Type=\"HyperSlab\">"
         "<DataItem Dimensions=\"3 1\" Format=\"XML\">" + std::to_string(col) + " " + std::to_string(cols) + " " +
         std::to_string(rows) + "</DataItem>" + item(h5, dataset, rows * cols, 0) + "</DataItem>";
}

/// Columns col, col + 1, col + 2 as a rows × 3 vector: the three columns
/// interlaced (the XDMF 3 operator '#'; each read by JOIN first, since '#'
/// takes its type from its operands before reading them).
std::string vector3(const std::string& h5, const std::string& dataset, long rows, long cols, long col) {
  return "<DataItem ItemType=\"Function\" Function=\"JOIN($0) # JOIN($1) # JOIN($2)\" Dimensions=\"" + dims(rows, 3) + "\">" +
         column(h5, dataset, rows, cols, col) + column(h5, dataset, rows, cols, col + 1) +
         column(h5, dataset, rows, cols, col + 2) + "</DataItem>";
}

std::string attribute(const std::string& name, const char* kind, const char* centre, const std::string& data) {
  return "  <Attribute Name=\"" + name + "\" AttributeType=\"" + kind + "\" Center=\"" + centre + "\">" + data +
         "</Attribute>\n";
}

}  // namespace

XdmfSeries::XdmfSeries(const std::string& path, XdmfLayout layout, const std::vector<long>& steps)
    : path_(path), layout_(std::move(layout)) {
  std::FILE* f = std::fopen(path_.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path_ + "'");
  std::string text = kHead;
  for (long s : steps) text += grids(s);
  text += kTail;
  std::fwrite(text.data(), 1, text.size(), f);
  if (std::fclose(f) != 0) throw std::runtime_error("writing '" + path_ + "' failed");
}

void XdmfSeries::add_step(long step) {
  std::FILE* f = std::fopen(path_.c_str(), "r+b");
  if (!f) throw std::runtime_error("cannot write '" + path_ + "'");
  const std::string text = grids(step) + kTail;
  const long tail = long(std::char_traits<char>::length(kTail));
  const bool ok = std::fseek(f, -tail, SEEK_END) == 0 && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("writing '" + path_ + "' failed");
}

std::string XdmfSeries::grids(long step) const {
  const XdmfLayout& l = layout_;
  const std::string& h5 = l.h5_name;
  char name[32];
  std::snprintf(name, sizeof name, "/steps/%06ld", step);
  const std::string g = name;
  const long np = l.n_particles, nl = l.n_links, nh = long(l.history_columns.size());
  std::string s = "<Grid Name=\"step " + std::to_string(step) + "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
                  "<Time Value=\"" + std::to_string(step) + "\"/>\n";
  s += "<Grid Name=\"particles\" GridType=\"Uniform\">\n"
       " <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(np) +
       "\" NodesPerElement=\"1\">" + item(h5, "/nodes/vertex", np, 0, "Int") + "</Topology>\n"
       " <Geometry GeometryType=\"XYZ\">" + item(h5, "/nodes/x", np, 3) + "</Geometry>\n";
  s += attribute("displacement", "Vector", "Node", vector3(h5, g + "/u", np, 6, 0));
  s += attribute("rotation", "Vector", "Node", vector3(h5, g + "/u", np, 6, 3));
  s += attribute("radius", "Scalar", "Node", item(h5, "/nodes/radius", np, 0));
  s += attribute("particle_index", "Scalar", "Node", item(h5, "/nodes/particle_index", np, 0, "Int"));
  s += "</Grid>\n";
  if (nl > 0) {
    const long k = l.facet_vertices;
    s += "<Grid Name=\"facets\" GridType=\"Uniform\">\n"
         " <Topology TopologyType=\"Polygon\" NumberOfElements=\"" + std::to_string(nl) + "\" NodesPerElement=\"" +
         std::to_string(k) + "\">" + item(h5, "/links/facet_polygons", nl, k, "Int") + "</Topology>\n"
         " <Geometry GeometryType=\"XYZ\">" + item(h5, "/links/facet_points", k * nl, 3) + "</Geometry>\n";
    s += attribute("damage", "Scalar", "Cell", item(h5, g + "/damage", nl, 0));
    s += attribute("broken", "Scalar", "Cell", item(h5, g + "/broken", nl, 0, "Char", 1));
    s += attribute("opening", "Scalar", "Cell", item(h5, g + "/opening", nl, 0));
    s += attribute("sliding", "Scalar", "Cell", item(h5, g + "/sliding", nl, 0));
    s += attribute("stress", "Vector", "Cell", item(h5, g + "/stress", nl, 3));
    s += attribute("normal", "Vector", "Cell", item(h5, "/links/normal", nl, 3));
    s += attribute("image", "Vector", "Cell", item(h5, "/links/shift", nl, 3, "Int"));
    s += attribute("area", "Scalar", "Cell", item(h5, "/links/area", nl, 0));
    s += attribute("length", "Scalar", "Cell", item(h5, "/links/length", nl, 0));
    s += attribute("link_id", "Scalar", "Cell", item(h5, "/links/global_id", nl, 0, "Int"));
    for (long c = 0; c < nh; ++c)
      s += attribute(l.history_columns[size_t(c)], "Scalar", "Cell", column(h5, g + "/history", nl, nh, c));
    s += "</Grid>\n";
  }
  return s + "</Grid>\n";
}

}  // namespace linkfem
