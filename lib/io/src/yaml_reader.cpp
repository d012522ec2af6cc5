#include "wolf/io/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wolf {
namespace {

// The largest scenario or config file read (bytes).
constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{16} << 20;

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return quote(n.Scalar());
    default:
      return "an undefined value";
  }
}

// Tags other than the implicit ones ("?" plain, "!" quoted). WOLF gives no
// tag a meaning, so one written is a mistake (or a probe) and refused.
bool has_explicit_tag(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  return !tag.empty() && tag != "?" && tag != "!";
}

// The largest sequence index a key path may name.
constexpr std::size_t kMaxIndexDigits = 9;

// Splits "agents[0].initial_state.r_DC_H_m" into {"agents", "[0]",
// "initial_state", ...}. Strict: keys are non-empty and free of blanks,
// indices are decimal; `fail(column, message)` (column 1-based) reports the
// first fault and does not return.
template <typename Fail>
std::vector<std::string> split_path(const std::string& path, const Fail& fail) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  auto key = [&] {
    const std::size_t start = i;
    while (i < path.size() && path[i] != '.' && path[i] != '[') {
      if (path[i] == ']' || std::isspace(static_cast<unsigned char>(path[i])))
        fail(i + 1, std::string("unexpected '") + path[i] + "' in a key");
      ++i;
    }
    if (i == start) fail(start + 1, "empty key");
    tokens.push_back(path.substr(start, i - start));
  };
  if (path.empty()) fail(1, "empty key path");
  if (path[0] != '[') key();
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      key();
      continue;
    }
    const std::size_t open = i++;  // path[open] == '['
    const std::size_t close = path.find(']', open);
    if (close == std::string::npos) fail(open + 1, "'[' without ']'");
    const std::string digits = path.substr(open + 1, close - open - 1);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      fail(open + 2, "an index is a non-negative whole number, got '" + digits + "'");
    if (digits.size() > kMaxIndexDigits) fail(open + 2, "index " + digits + " is out of range");
    tokens.push_back(path.substr(open, close - open + 1));
    i = close + 1;
    if (i < path.size() && path[i] != '.' && path[i] != '[')
      fail(i + 1, "expected '.' or '[' after ']'");
  }
  return tokens;
}

// The index of a "[N]" token (split_path bounds N), or none for a key.
std::optional<long> parse_index(const std::string& token) {
  if (token.size() < 3 || token.front() != '[' || token.back() != ']') return std::nullopt;
  return std::stol(token.substr(1, token.size() - 2));
}

bool path_within(const std::string& path, const std::string& prefix) {
  if (path.rfind(prefix, 0) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

// Where a second document of `text` starts, if there is one. Parses at most
// two documents: YAML::LoadAll loops without end (and without bound on
// memory) on some malformed input (a file holding ","), where yaml-cpp 0.7
// keeps reporting empty documents at position 0 without consuming the stream.
std::optional<YAML::Mark> second_document_start(const std::string& text) {
  class DocumentStarts : public YAML::EventHandler {
   public:
    std::vector<YAML::Mark> starts;
    void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } handler;
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  for (int k = 0; k < 2 && parser.HandleNextDocument(handler); ++k) {
  }
  if (handler.starts.size() < 2) return std::nullopt;
  return handler.starts[1];
}

}  // namespace

YamlNode::YamlNode(const YAML::Node& node) : node_(std::make_shared<const YAML::Node>(node)) {}

bool YamlNode::is_scalar() const {
  return node_->IsScalar();
}

std::string YamlNode::scalar() const {
  return node_->IsScalar() ? node_->Scalar() : std::string();
}

Override parse_override(const std::string& argument, int index) {
  const std::string origin = "--set[" + std::to_string(index) + "]";
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError({{origin, 1, 1, "", "expected key.path=value, got '" + argument + "'"}});
  return {argument.substr(0, eq), argument.substr(eq + 1), origin, static_cast<int>(eq) + 2};
}

YamlDocument YamlDocument::load_file(const std::string& path,
                                     const std::vector<Override>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError({{path, 0, 0, "", "no such file"}});
  // Regular files only (a directory read as an empty document; /dev/zero
  // never ends), and of a size an input file can have.
  if (!fs::is_regular_file(path, ec))
    throw InputError({{path, 0, 0, "", "not a regular file (a directory, device or pipe)"}});
  if (fs::file_size(path, ec) > kMaxInputBytes)
    throw InputError({{path, 0, 0, "",
                       "larger than " + std::to_string(kMaxInputBytes >> 20) +
                           " MiB: not a scenario or config"}});
  std::ifstream in(path);
  if (!in) throw InputError({{path, 0, 0, "", "cannot open file"}});
  std::stringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path, overrides);
}

YamlDocument YamlDocument::load_string(const std::string& text, const std::string& name,
                                       const std::vector<Override>& overrides) {
  YamlDocument doc;
  doc.file_ = name;
  try {
    // A file holds one document; a second one (and a syntax error after a
    // '---') is an error.
    if (const auto second = second_document_start(text))
      throw InputError(
          {{name, second->line + 1, second->column + 1, "",
            second->pos == 0 ? "YAML syntax error: no document can start here"
                             : "a second YAML document: a file holds one scenario or config"}});
    doc.root_ = std::make_shared<YAML::Node>(YAML::Load(text));
  } catch (const YAML::ParserException& e) {
    throw InputError(
        {{name, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg}});
  }
  if (doc.root_->IsNull()) doc.root_ = std::make_shared<YAML::Node>(YAML::NodeType::Map);
  for (const auto& o : overrides) doc.apply(o);
  doc.check_structure();
  return doc;
}

void YamlDocument::check_structure() const {
  std::vector<Diagnostic> errors;
  // Depth-first over the tree; `path` is the key path of `n`.
  std::function<void(const YAML::Node&, const std::string&)> visit = [&](const YAML::Node& n,
                                                                         const std::string& path) {
    if (has_explicit_tag(n))
      errors.push_back(locate(n, path, "YAML tag '" + n.Tag() + "' is not allowed here"));
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) visit(n[i], path + "[" + std::to_string(i) + "]");
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) {
          errors.push_back(
              locate(kv.first, path, "a key must be a name, got " + describe(kv.first)));
          continue;
        }
        if (has_explicit_tag(kv.first))
          errors.push_back(
              locate(kv.first, path, "YAML tag '" + kv.first.Tag() + "' is not allowed on a key"));
        visit(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar());
      }
    }
  };
  visit(*root_, "");
  if (!errors.empty()) throw InputError(std::move(errors));
}

YamlDocument YamlDocument::defaults(const std::string& name,
                                    const std::vector<Override>& overrides) {
  YamlDocument doc;
  doc.file_ = name;
  doc.built_in_ = true;
  doc.root_ = std::make_shared<YAML::Node>(YAML::NodeType::Map);
  for (const auto& o : overrides) doc.apply(o);
  doc.check_structure();
  return doc;
}

void YamlDocument::apply(const Override& o) {
  auto fail = [&](const std::string& message) {
    throw InputError({{o.origin, 1, 1, o.path, message}});
  };
  const std::vector<std::string> tokens =
      split_path(o.path, [&](std::size_t column, const std::string& message) {
        throw InputError(
            {{o.origin, 1, static_cast<int>(column), o.path, "malformed key path: " + message}});
      });
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::ParserException& e) {
    throw InputError({{o.origin, 1, o.value_column + e.mark.column, o.path,
                       "YAML syntax error in value: " + e.msg}});
  }
  YAML::Node current;
  current.reset(*root_);
  std::string canonical;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const std::string& token = tokens[k];
    const bool last = k + 1 == tokens.size();
    if (current.IsSequence()) {
      std::optional<long> index = parse_index(token);
      if (!index) {  // select an element by its `name`
        for (std::size_t i = 0; i < current.size(); ++i) {
          const YAML::Node element = current[i];
          if (element.IsMap() && element["name"] && element["name"].IsScalar() &&
              element["name"].Scalar() == token)
            index = static_cast<long>(i);
        }
      }
      if (!index || *index >= static_cast<long>(current.size()))
        fail("no element '" + token + "' in '" + (canonical.empty() ? "<root>" : canonical) + "'");
      canonical += "[" + std::to_string(*index) + "]";
      if (last) {
        current[static_cast<std::size_t>(*index)] = value;
      } else {
        YAML::Node next = current[static_cast<std::size_t>(*index)];
        current.reset(next);
      }
      continue;
    }
    if (token.front() == '[') fail("'" + canonical + "' is not a sequence");
    if (!current.IsMap() && !current.IsNull())
      fail("'" + canonical + "' is a scalar and has no key '" + token + "'");
    canonical += (canonical.empty() ? "" : ".") + token;
    if (last) {
      current[token] = value;
    } else {
      if (!current[token]) current[token] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = current[token];
      current.reset(next);
    }
  }
  overrides_.push_back({canonical, o});
}

Diagnostic YamlDocument::locate(const YamlNode& node, const std::string& key_path,
                                const std::string& message) const {
  return locate(node.node(), key_path, message);
}

void YamlDocument::ensure_mappings(const std::vector<std::string>& keys) {
  YAML::Node& root = *root_;
  if (!root.IsMap()) return;
  for (const auto& key : keys)
    if (!root[key] || root[key].IsNull()) root[key] = YAML::Node(YAML::NodeType::Map);
}

Diagnostic YamlDocument::locate(const YAML::Node& node, const std::string& key_path,
                                const std::string& message) const {
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    if (!path_within(key_path, it->canonical_path)) continue;
    const int column = it->spec.value_column + (mark.is_null() ? 0 : mark.column);
    return {it->spec.origin, 1, column, key_path, message};
  }
  if (mark.is_null() && built_in_) return {file_, 0, 0, key_path, message};
  // Nodes without a mark (an empty file's root) point at the start of the file.
  if (mark.is_null()) return {file_, 1, 1, key_path, message};
  return {file_, mark.line + 1, mark.column + 1, key_path, message};
}

std::string YamlDocument::emit() const {
  YAML::Emitter out;
  out << *root_;
  return std::string(out.c_str()) + "\n";
}

void Diagnostics::add(const YamlNode& node, const std::string& key_path,
                      const std::string& message) {
  add(node.node(), key_path, message);
}

void Diagnostics::add(const YAML::Node& node, const std::string& key_path,
                      const std::string& message) {
  list_.push_back(doc_.locate(node, key_path, message));
}

void Diagnostics::add_at(const std::string& key_path, const std::string& message) {
  list_.push_back(sources_.at(key_path, message));
}

void Diagnostics::record(const YamlNode& node, const std::string& key_path) {
  record(node.node(), key_path);
}

void Diagnostics::record(const YAML::Node& node, const std::string& key_path) {
  sources_.record(key_path, doc_.locate(node, key_path, ""));
}

void Diagnostics::throw_if_any() const {
  if (list_.empty()) return;
  std::vector<Diagnostic> sorted = list_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    if (a.file != b.file) return a.file < b.file;
    if (a.line != b.line) return a.line < b.line;
    return a.column < b.column;
  });
  throw InputError(std::move(sorted));
}

NumberCheck positive() {
  return [](double v) { return v > 0.0 ? "" : "must be positive, got " + format_number(v); };
}

NumberCheck non_negative() {
  return [](double v) { return v >= 0.0 ? "" : "must be non-negative, got " + format_number(v); };
}

NumberCheck in_range(double lo, double hi) {
  return [lo, hi](double v) {
    return (v >= lo && v <= hi) ? std::string()
                                : "must be in [" + format_number(lo) + ", " + format_number(hi) +
                                      "], got " + format_number(v);
  };
}

NumberCheck in_half_open(double lo, double hi) {
  return [lo, hi](double v) {
    return (v >= lo && v < hi) ? std::string()
                               : "must be in [" + format_number(lo) + ", " + format_number(hi) +
                                     "), got " + format_number(v);
  };
}

NumberCheck in_open(double lo, double hi) {
  return [lo, hi](double v) {
    return (v > lo && v < hi) ? std::string()
                              : "must be in (" + format_number(lo) + ", " + format_number(hi) +
                                    "), got " + format_number(v);
  };
}

MapReader::MapReader(const YamlNode& node, std::string path, Diagnostics& diag, bool optional)
    : MapReader(node.node(), std::move(path), diag, optional) {}

MapReader::MapReader(const YAML::Node& node, std::string path, Diagnostics& diag, bool optional)
    : node_(std::make_shared<YAML::Node>(node)), path_(std::move(path)), diag_(diag) {
  if ((!(*node_).IsDefined() || (*node_).IsNull()) && optional) {
    valid_ = false;
    return;
  }
  if (!(*node_).IsMap()) {
    diag_.add((*node_), path_, "expected a mapping, got " + describe((*node_)));
    valid_ = false;
  }
  if (path_.empty()) diag_.record((*node_), path_);
}

std::vector<std::string> MapReader::keys() const {
  std::vector<std::string> out;
  if (!valid_) return out;
  for (const auto& kv : *node_) out.push_back(kv.first.Scalar());
  return out;
}

bool MapReader::is_mapping(const std::string& key) const {
  if (!valid_) return false;
  const YAML::Node& n = *node_;
  const YAML::Node value = n[key];
  return value && value.IsMap();
}

std::string MapReader::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool MapReader::has(const std::string& key) const {
  if (!valid_) return false;
  const YAML::Node& n = *node_;
  return static_cast<bool>(n[key]);
}

YAML::Node MapReader::get(const std::string& key) {
  known_.insert(key);
  if (!valid_) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& n = *node_;
  YAML::Node value = n[key];
  // A default written into the tree has no mark: it is located at its mapping.
  diag_.record(value && !value.Mark().is_null() ? value : (*node_), child_path(key));
  return value;
}

void MapReader::error(const std::string& key, const std::string& message) {
  const YAML::Node value = get(key);
  diag_.add(value.IsDefined() ? value : (*node_), child_path(key), message);
}

void MapReader::error_here(const std::string& message) {
  diag_.add((*node_), path_, message);
}

std::optional<double> MapReader::to_number(const YAML::Node& value, const std::string& path) {
  if (!value.IsScalar()) {
    diag_.add(value, path, "expected a number, got " + describe(value));
    return std::nullopt;
  }
  double v = 0.0;
  if (!YAML::convert<double>::decode(value, v)) {
    diag_.add(value, path, "expected a number, got " + describe(value));
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    diag_.add(value, path, "must be finite, got " + describe(value));
    return std::nullopt;
  }
  return v;
}

double MapReader::number(const std::string& key, const NumberCheck& check) {
  const YAML::Node value = get(key);
  if (!valid_) return 0.0;
  if (!value) {
    diag_.add((*node_), child_path(key), "missing required key");
    return 0.0;
  }
  const auto v = to_number(value, child_path(key));
  if (!v) return 0.0;
  if (check) {
    const std::string message = check(*v);
    if (!message.empty()) diag_.add(value, child_path(key), message);
  }
  return *v;
}

bool MapReader::take_default(const std::string& key, const YAML::Node& default_value) {
  known_.insert(key);
  if (!valid_) return true;
  if (has(key)) return false;
  (*node_)[key] = default_value;
  return true;
}

double MapReader::number(const std::string& key, double default_value, const NumberCheck& check) {
  if (take_default(key, YAML::Node(default_value))) return default_value;
  return number(key, check);
}

long MapReader::integer(const std::string& key, long lo, long hi) {
  const YAML::Node value = get(key);
  if (!valid_) return lo;
  if (!value) {
    diag_.add((*node_), child_path(key), "missing required key");
    return lo;
  }
  long v = 0;
  if (!value.IsScalar() || !YAML::convert<long>::decode(value, v)) {
    diag_.add(value, child_path(key), "expected an integer, got " + describe(value));
    return lo;
  }
  if (v < lo || v > hi) {
    diag_.add(value, child_path(key),
              "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
    // The error is recorded; what the caller sizes with stays in range.
    return std::clamp(v, lo, hi);
  }
  return v;
}

long MapReader::integer(const std::string& key, long default_value, long lo, long hi) {
  if (take_default(key, YAML::Node(default_value))) return default_value;
  return integer(key, lo, hi);
}

std::string MapReader::string(const std::string& key) {
  const YAML::Node value = get(key);
  if (!valid_) return {};
  if (!value) {
    diag_.add((*node_), child_path(key), "missing required key");
    return {};
  }
  if (!value.IsScalar()) {
    diag_.add(value, child_path(key), "expected a string, got " + describe(value));
    return {};
  }
  return value.Scalar();
}

std::string MapReader::choice(const std::string& key, const std::vector<std::string>& allowed,
                              const std::string& default_value) {
  if (valid_ && !has(key)) {
    known_.insert(key);
    if (default_value.empty()) {
      diag_.add((*node_), child_path(key), "missing required key");
      return {};
    }
    (*node_)[key] = default_value;
    return default_value;
  }
  const std::string v = string(key);
  if (!valid_ || v.empty()) return v;
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    diag_.add(get(key), child_path(key), "must be one of " + list + "; got '" + v + "'");
  }
  return v;
}

Eigen::VectorXd MapReader::vector(const std::string& key, int size, const NumberCheck& check) {
  const YAML::Node value = get(key);
  const Eigen::VectorXd fallback = Eigen::VectorXd::Zero(std::max(size, 0));
  if (!valid_) return fallback;
  if (!value) {
    diag_.add((*node_), child_path(key), "missing required key");
    return fallback;
  }
  if (!value.IsSequence()) {
    diag_.add(value, child_path(key),
              "expected a sequence of " + (size >= 0 ? std::to_string(size) + " " : "") +
                  "numbers, got " + describe(value));
    return fallback;
  }
  const int n = static_cast<int>(value.size());
  if (size >= 0 && n != size) {
    diag_.add(value, child_path(key),
              "expected " + std::to_string(size) + " values, got " + std::to_string(n));
    return fallback;
  }
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    const std::string element_path = child_path(key) + "[" + std::to_string(i) + "]";
    const auto x = to_number(value[static_cast<std::size_t>(i)], element_path);
    v(i) = x.value_or(0.0);
    if (x && check) {
      const std::string message = check(*x);
      if (!message.empty()) diag_.add(value[static_cast<std::size_t>(i)], element_path, message);
    }
  }
  return v;
}

std::optional<Eigen::VectorXd> MapReader::optional_vector(const std::string& key, int size) {
  known_.insert(key);
  if (!has(key)) return std::nullopt;
  return vector(key, size);
}

Eigen::MatrixXd MapReader::matrix(const std::string& key, int rows, int cols) {
  const YAML::Node value = get(key);
  const Eigen::MatrixXd fallback = Eigen::MatrixXd::Zero(std::max(rows, 0), std::max(cols, 0));
  if (!valid_) return fallback;
  if (!value) {
    diag_.add((*node_), child_path(key), "missing required key");
    return fallback;
  }
  if (!value.IsSequence() || value.size() == 0) {
    diag_.add(value, child_path(key),
              "expected a matrix (a sequence of rows), got " + describe(value));
    return fallback;
  }
  const int r = static_cast<int>(value.size());
  if (rows >= 0 && r != rows) {
    diag_.add(value, child_path(key),
              "expected " + std::to_string(rows) + " rows, got " + std::to_string(r));
    return fallback;
  }
  const YAML::Node first = value[0];
  const int c = cols >= 0 ? cols : (first.IsSequence() ? static_cast<int>(first.size()) : 0);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(r, c);
  bool ok = true;
  for (int i = 0; i < r; ++i) {
    const YAML::Node row = value[static_cast<std::size_t>(i)];
    const std::string row_path = child_path(key) + "[" + std::to_string(i) + "]";
    if (!row.IsSequence() || static_cast<int>(row.size()) != c) {
      diag_.add(row, row_path,
                "expected a row of " + std::to_string(c) + " numbers, got " +
                    (row.IsSequence() ? std::to_string(row.size()) + " values" : describe(row)));
      ok = false;
      continue;
    }
    for (int j = 0; j < c; ++j) {
      const auto x =
          to_number(row[static_cast<std::size_t>(j)], row_path + "[" + std::to_string(j) + "]");
      if (!x) ok = false;
      m(i, j) = x.value_or(0.0);
    }
  }
  return ok ? m : fallback;
}

bool MapReader::boolean(const std::string& key, bool default_value) {
  if (take_default(key, YAML::Node(default_value))) return default_value;
  const YAML::Node value = get(key);
  bool v = default_value;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, v))
    diag_.add(value, child_path(key), "expected true or false, got " + describe(value));
  return v;
}

MapReader MapReader::map(const std::string& key, bool optional) {
  const YAML::Node value = get(key);
  if (valid_ && !value && !optional) diag_.add((*node_), child_path(key), "missing required key");
  // A key written with nothing after it is an empty mapping by mistake, not
  // a mapping of defaults ({} says that): its required keys would go unread.
  if (valid_ && value && value.IsNull())
    diag_.add(value, child_path(key), "is empty (write {} for a mapping of defaults)");
  // A missing key's node is a "zombie" that yaml-cpp refuses to copy from
  // (InvalidNode): an undefined node stands for it.
  return MapReader(value ? value : YAML::Node(YAML::NodeType::Undefined), child_path(key), diag_,
                   /*optional=*/true);
}

std::vector<std::pair<YamlNode, std::string>> MapReader::sequence(const std::string& key,
                                                                  bool optional) {
  const YAML::Node value = get(key);
  std::vector<std::pair<YamlNode, std::string>> elements;
  if (!valid_) return elements;
  if (!value || value.IsNull()) {
    if (!optional) diag_.add((*node_), child_path(key), "missing required key");
    return elements;
  }
  if (!value.IsSequence()) {
    diag_.add(value, child_path(key), "expected a sequence, got " + describe(value));
    return elements;
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    elements.emplace_back(YamlNode(value[i]), child_path(key) + "[" + std::to_string(i) + "]");
    diag_.record(value[i], elements.back().second);
  }
  return elements;
}

void MapReader::finish() {
  if (!valid_) return;
  std::set<std::string> seen;
  for (const auto& kv : (*node_)) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      diag_.add(kv.first, child_path(key), "duplicate key");
      continue;
    }
    if (known_.count(key)) continue;
    std::string allowed;
    for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
    diag_.add(kv.first, child_path(key), "unknown key (allowed: " + allowed + ")");
  }
}

}  // namespace wolf
