#pragma once
// Strict, located reading of YAML input files.
//
// A YamlDocument is a parsed file with the command-line overrides
// (`--set key.path=value`) already applied. MapReader reads one mapping:
// every typed getter validates its value and records a Diagnostic
// (`FILE:LINE:COL: key.path: message`) instead of throwing, so all problems of
// a file are reported together; finish() reports unknown and duplicate keys.
// Defaults of absent optional keys are written back into the tree, so the
// document emitted afterwards is the effective input.
//
// yaml-cpp stays inside lib/io: the nodes handed out are opaque YamlNodes.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "wolf/core/error.hpp"

namespace YAML {
class Node;
}

namespace wolf {

// A node of a loaded document (a handle: copies refer to the same node).
class YamlNode {
 public:
  bool is_scalar() const;
  std::string scalar() const;  // its text; empty unless a scalar

 private:
  friend class YamlDocument;
  friend class Diagnostics;
  friend class MapReader;
  explicit YamlNode(const YAML::Node& node);
  const YAML::Node& node() const { return *node_; }
  std::shared_ptr<const YAML::Node> node_;
};

struct Override {
  std::string path;      // e.g. "agents[0].mass_kg" or "agents.inspector.mass_kg"
  std::string value;     // parsed as YAML
  std::string origin;    // how to name it in messages, e.g. "--set[1]"
  int value_column = 1;  // 1-based column of the value in the argument
};

// Parses `key.path=value`; throws InputError on a malformed argument.
Override parse_override(const std::string& argument, int index);

class YamlDocument {
 public:
  // Throws InputError on unreadable files, syntax errors and overrides whose
  // path cannot be applied.
  static YamlDocument load_file(const std::string& path, const std::vector<Override>& overrides);
  static YamlDocument load_string(const std::string& text, const std::string& name,
                                  const std::vector<Override>& overrides);
  // An empty document standing for built-in defaults: its locations name
  // `name` alone (there is no line to point at).
  static YamlDocument defaults(const std::string& name, const std::vector<Override>& overrides);

  YamlNode root() const { return YamlNode(*root_); }
  const std::string& file() const { return file_; }
  // Creates each of the root mapping's `keys` that is absent or null as an
  // empty mapping (so that its defaults appear in the effective document).
  void ensure_mappings(const std::vector<std::string>& keys);
  // Where a diagnostic at `key_path` (with the node's mark) points to.
  Diagnostic locate(const YamlNode& node, const std::string& key_path,
                    const std::string& message) const;
  std::string emit() const;

 private:
  struct AppliedOverride {
    std::string canonical_path;
    Override spec;
  };
  friend class Diagnostics;
  void apply(const Override& o);
  // Refuses explicit tags and keys that are not scalars, wherever they are.
  void check_structure() const;
  Diagnostic locate(const YAML::Node& node, const std::string& key_path,
                    const std::string& message) const;

  std::shared_ptr<YAML::Node> root_;
  std::string file_;
  bool built_in_ = false;
  std::vector<AppliedOverride> overrides_;
};

class Diagnostics {
 public:
  explicit Diagnostics(const YamlDocument& doc) : doc_(doc), sources_(doc.file()) {}
  void add(const YamlNode& node, const std::string& key_path, const std::string& message);
  // At where `key_path` (or its nearest ancestor) was read; for checks that
  // combine values already read (no node subscripting, which may throw).
  void add_at(const std::string& key_path, const std::string& message);
  // Notes where `key_path` was read (for checks made after reading).
  void record(const YamlNode& node, const std::string& key_path);
  bool empty() const { return list_.empty(); }
  const std::vector<Diagnostic>& list() const { return list_; }
  const SourceMap& sources() const { return sources_; }
  void throw_if_any() const;

 private:
  friend class MapReader;
  void add(const YAML::Node& node, const std::string& key_path, const std::string& message);
  void record(const YAML::Node& node, const std::string& key_path);

  const YamlDocument& doc_;
  SourceMap sources_;
  std::vector<Diagnostic> list_;
};

// A check on a number: returns an error message, or empty when valid.
using NumberCheck = std::function<std::string(double)>;
NumberCheck positive();
NumberCheck non_negative();
NumberCheck in_range(double lo, double hi);      // lo <= v <= hi
NumberCheck in_half_open(double lo, double hi);  // lo <= v < hi
NumberCheck in_open(double lo, double hi);       // lo < v < hi

class MapReader {
 public:
  // `node` must be a mapping; a missing (null) node reads as an empty mapping
  // when `optional` is set.
  MapReader(const YamlNode& node, std::string path, Diagnostics& diag, bool optional = false);

  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  std::string child_path(const std::string& key) const;
  // The mapping's keys, in order (none when it is not a valid mapping).
  std::vector<std::string> keys() const;
  // Whether `key` holds a mapping.
  bool is_mapping(const std::string& key) const;
  Diagnostics& diagnostics() const { return diag_; }

  double number(const std::string& key, const NumberCheck& check = {});
  double number(const std::string& key, double default_value, const NumberCheck& check = {});
  long integer(const std::string& key, long default_value, long lo, long hi);
  long integer(const std::string& key, long lo, long hi);
  std::string string(const std::string& key);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& default_value);
  // Sequence of `size` numbers (any size when size < 0).
  Eigen::VectorXd vector(const std::string& key, int size, const NumberCheck& check = {});
  std::optional<Eigen::VectorXd> optional_vector(const std::string& key, int size);
  // Sequence of `rows` sequences of `cols` numbers (any size when < 0).
  Eigen::MatrixXd matrix(const std::string& key, int rows, int cols);
  bool boolean(const std::string& key, bool default_value);
  // Marks a key as known without reading it (read elsewhere).
  void allow(const std::string& key) { known_.insert(key); }
  MapReader map(const std::string& key, bool optional = false);
  // Elements of a sequence with their key paths ("agents[0]").
  std::vector<std::pair<YamlNode, std::string>> sequence(const std::string& key,
                                                         bool optional = false);

  // Reports keys never asked for and duplicate keys.
  void finish();

  void error(const std::string& key, const std::string& message);
  void error_here(const std::string& message);

 private:
  MapReader(const YAML::Node& node, std::string path, Diagnostics& diag, bool optional);
  YAML::Node get(const std::string& key);
  // Marks `key` known; when it is absent (or the mapping is invalid) writes
  // the default into the tree and returns true.
  bool take_default(const std::string& key, const YAML::Node& default_value);
  std::optional<double> to_number(const YAML::Node& value, const std::string& path);

  std::shared_ptr<YAML::Node> node_;
  std::string path_;
  Diagnostics& diag_;
  std::set<std::string> known_;
  bool valid_ = true;
};

// Reads a scalar node as a double; records a diagnostic on failure.
std::optional<double> read_number(const YamlNode& value, const std::string& path,
                                  Diagnostics& diag);

}  // namespace wolf
