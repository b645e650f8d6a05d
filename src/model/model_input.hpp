#pragma once
/// The deck's model records, read and validated once (docs/architecture.md, "Data flow") before any
/// heavy work: cell, packing, link rule or explicit links, materials, output.
/// Records that belong to the analysis (e.g. Load) are passed on unparsed.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deck/params.hpp"
#include "materials/link_material.hpp"
#include "packing/packing.hpp"

namespace linkfem {

/// Reads a text file named in a deck (collectively under MPI: rank 0 reads).
using TextFileReader = std::function<std::string(const std::string& path, const SourceLoc& where)>;

struct LinksRule {
  double ratio = 1.0;                  ///< interaction ratio I_R
  int material = 0;
  std::optional<double> area;          ///< facet area; default π r² (1)
  std::string element = "ParticleLink";
  std::string periodic_element = "PeriodicLink";
  /// "sphere": links at L <= I_R (r_i + r_j), facet π min(r)² at the midpoint;
  /// "power": the faces of the periodic power diagram (area, centroid).
  std::string geometry = "sphere";
  SourceLoc loc;
};

struct ExplicitLink {
  long id = 0;
  long i = 0, j = 0;                   ///< particle ids as in the Particle records
  Eigen::Vector3i image{0, 0, 0};
  int material = 0;
  std::optional<double> area;
  SourceLoc loc;
};

struct MaterialInput {
  int id = 0;
  std::string type;
  std::shared_ptr<const LinkMaterial> material;
  SourceLoc loc;
};

struct ModelInput {
  std::string deck_path;
  std::string deck_dir;                ///< for resolving relative paths
  std::string deck_text;               ///< for provenance
  std::string analysis;                ///< Analysis type
  ParamValues analysis_params;
  Packing packing;                     ///< on rank 0 only, in a parallel run
  std::string packing_source;          ///< file path, "generated", or "Particle records"
  std::vector<long> particle_ids;      ///< ids of explicit Particle records (else 0..N-1)
  std::optional<LinksRule> links_rule;
  std::vector<ExplicitLink> explicit_links;
  std::map<int, MaterialInput> materials;
  std::string output_dir;  ///< the Output record's dir or out/DECKNAME, relative to the deck
  std::vector<Record> analysis_records;
};

/// Parse and validate the model records of a deck. `analysis_records` lists the
/// record keywords the chosen analysis accepts (they are collected, not parsed).
/// Throws InputError with file:line:col. Without `load_packing` the packing is
/// neither read nor generated (ranks other than 0 of a parallel run: build_model
/// takes the particles from rank 0) and the checks that need it are left out.
ModelInput read_model_input(const Deck& deck, const TextFileReader& read_file, bool load_packing = true);

/// Resolve a path relative to the deck's folder.
std::string resolve_path(const std::string& deck_dir, const std::string& path);

}  // namespace linkfem
