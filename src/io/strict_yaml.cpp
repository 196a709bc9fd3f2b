#include "read_file.h"

#include <edgegrasp/io/strict_yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

namespace edgegrasp {
namespace io {

namespace {
std::string
scalarText(const YAML::Node& n)
{
  if (n.IsScalar())
    return "'" + n.Scalar() + "'";
  if (n.IsSequence())
    return "a sequence";
  if (n.IsMap())
    return "a mapping";
  return "nothing";
}
} // namespace

YAML::Node
loadYamlFile(const std::string& path)
{
  const FileBytes bytes = readRegularFile(path, kMaxYamlBytes, true);
  return parseYamlText(path, std::string(bytes.data.get(), bytes.size));
}

YAML::Node
parseYamlText(const std::string& name, const std::string& text)
{
  // One document: a document marker ("---" or "...", at the start of a line) after the
  // first content line starts another. Checked on the text, because yaml-cpp's LoadAll
  // loops without end, allocating, on some malformed input (a stray ',' line).
  std::size_t pos = 0, line = 0;
  bool content = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos)
      end = text.size();
    const std::string l = text.substr(pos, end - pos);
    ++line;
    pos = end + 1;
    const bool marker = (l.rfind("---", 0) == 0 || l.rfind("...", 0) == 0) &&
                        (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && content)
      throw InputError(name + ": line " + std::to_string(line) +
                       ": a second YAML document; one document per file expected");
    // Content may follow the marker on its own line ("--- {a: 1}").
    const std::size_t first = l.find_first_not_of(" \t\r", marker ? 3 : 0);
    if (first != std::string::npos && l[first] != '#' && (marker || l[0] != '%'))
      content = true;
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name + ": invalid YAML at line " +
                     std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const std::exception& e) {
    throw InputError(name + ": invalid YAML: " + e.what());
  }
  if (!doc.IsMap())
    throw InputError(name + ": expected a YAML mapping at the top level");
  return doc;
}

namespace {

// Levenshtein distance, for short key names.
std::size_t
editDistance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

} // namespace

StrictMap::StrictMap(const YAML::Node& node, std::string file, std::string path)
: node_(node), file_(std::move(file)), path_(std::move(path))
{
  if (!node_.IsMap())
    throw InputError(file_ + ": key '" + path_ + "': expected a mapping, got " +
                     scalarText(node_));
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar())
      throw InputError(file_ + ": line " + std::to_string(kv.first.Mark().line + 1) +
                       ": a key that is " + scalarText(kv.first) +
                       (path_.empty() ? std::string() : " in '" + path_ + "'") +
                       "; keys are plain names");
    const std::string k = kv.first.Scalar();
    if (!seen.insert(k).second)
      throw InputError(file_ + ": line " + std::to_string(kv.first.Mark().line + 1) +
                       ", key '" + (path_.empty() ? k : path_ + "." + k) +
                       "': duplicate key");
  }
}

std::string
StrictMap::where(const std::string& key) const
{
  std::string line;
  for (const auto& kv : node_)
    if (kv.first.Scalar() == key && kv.first.Mark().line >= 0) {
      line = " line " + std::to_string(kv.first.Mark().line + 1) + ",";
      break;
    }
  return file_ + ":" + line + " key '" + (path_.empty() ? key : path_ + "." + key) +
         "'";
}

bool
StrictMap::has(const std::string& key) const
{
  for (const auto& kv : node_)
    if (kv.first.Scalar() == key)
      return true;
  return false;
}

bool
StrictMap::isNull(const std::string& key)
{
  if (!has(key))
    return false;
  const std::optional<YAML::Node> n = find(key, false);
  return n && n->IsNull();
}

std::optional<YAML::Node>
StrictMap::find(const std::string& key, bool required)
{
  read_.insert(key);
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.Scalar() == key)
      return it->second;
  if (required) {
    // A key nobody has asked for, one edit from this one, is a typo ("sise" for
    // "size"): name it, not the key it hides. One edit and four letters at least, so
    // that sibling keys (fx/fy, workspace_min/max) are never taken for typos of each
    // other.
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!read_.count(k) && key.size() >= 4 && k.size() >= 4 &&
          editDistance(k, key) == 1)
        throw InputError(where(k) + ": unknown key (did you mean '" + key + "'?)");
    }
    throw InputError(where(key) + ": missing (required)");
  }
  return std::nullopt;
}

double
StrictMap::number(const std::string& key, double lo, double hi, const double* fallback)
{
  const std::optional<YAML::Node> n = find(key, fallback == nullptr);
  if (!n)
    return *fallback;
  double v = 0;
  bool ok = n->IsScalar();
  if (ok) {
    try {
      std::size_t used = 0;
      v = std::stod(n->Scalar(), &used);
      ok = used == n->Scalar().size() && std::isfinite(v);
    } catch (...) {
      ok = false;
    }
  }
  std::ostringstream range;
  range << "a number in [" << lo << ", " << hi << "]";
  if (!ok)
    throw InputError(where(key) + ": expected " + range.str() + ", got " +
                     scalarText(*n));
  if (v < lo || v > hi)
    throw InputError(where(key) + ": expected " + range.str() + ", got " + n->Scalar());
  return v;
}

int
StrictMap::integer(const std::string& key, int lo, int hi, const int* fallback)
{
  const std::optional<YAML::Node> n = find(key, fallback == nullptr);
  if (!n)
    return *fallback;
  long v = 0;
  bool ok = n->IsScalar();
  if (ok) {
    try {
      std::size_t used = 0;
      v = std::stol(n->Scalar(), &used);
      ok = used == n->Scalar().size();
    } catch (...) {
      ok = false;
    }
  }
  const std::string range =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!ok)
    throw InputError(where(key) + ": expected " + range + ", got " + scalarText(*n));
  if (v < lo || v > hi)
    throw InputError(where(key) + ": expected " + range + ", got " + n->Scalar());
  return static_cast<int>(v);
}

bool
StrictMap::boolean(const std::string& key, const bool* fallback)
{
  const std::optional<YAML::Node> n = find(key, fallback == nullptr);
  if (!n)
    return *fallback;
  if (n->IsScalar()) {
    const std::string& s = n->Scalar();
    if (s == "true")
      return true;
    if (s == "false")
      return false;
  }
  throw InputError(where(key) + ": expected true or false, got " + scalarText(*n));
}

std::string
StrictMap::text(const std::string& key, const std::string* fallback)
{
  const std::optional<YAML::Node> n = find(key, fallback == nullptr);
  if (!n)
    return *fallback;
  if (!n->IsScalar())
    throw InputError(where(key) + ": expected a string, got " + scalarText(*n));
  return n->Scalar();
}

std::vector<double>
StrictMap::numbers(const std::string& key, std::size_t count,
                   const std::vector<double>* fallback)
{
  const std::optional<YAML::Node> n = find(key, fallback == nullptr);
  if (!n)
    return *fallback;
  const std::string expect =
      "expected a sequence of " + std::to_string(count) + " numbers";
  if (!n->IsSequence() || n->size() != count)
    throw InputError(where(key) + ": " + expect + ", got " + scalarText(*n));
  std::vector<double> out;
  for (const auto& e : *n) {
    try {
      std::size_t used = 0;
      const double v = std::stod(e.Scalar(), &used);
      if (!e.IsScalar() || used != e.Scalar().size() || !std::isfinite(v))
        throw InputError("");
      out.push_back(v);
    } catch (...) {
      throw InputError(where(key) + ": " + expect + ", got element " + scalarText(e));
    }
  }
  return out;
}

StrictMap
StrictMap::map(const std::string& key, bool optional)
{
  const std::optional<YAML::Node> n = find(key, !optional);
  const std::string sub = path_.empty() ? key : path_ + "." + key;
  if (!n)
    return StrictMap(YAML::Node(YAML::NodeType::Map), file_, sub);
  return StrictMap(*n, file_, sub);
}

std::vector<StrictMap>
StrictMap::maps(const std::string& key, bool optional)
{
  const std::optional<YAML::Node> n = find(key, !optional);
  std::vector<StrictMap> out;
  if (!n)
    return out;
  if (!n->IsSequence())
    throw InputError(where(key) + ": expected a sequence of mappings, got " +
                     scalarText(*n));
  const std::string sub = path_.empty() ? key : path_ + "." + key;
  for (std::size_t i = 0; i < n->size(); ++i)
    out.emplace_back((*n)[i], file_, sub + "[" + std::to_string(i) + "]");
  return out;
}

void
StrictMap::done() const
{
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!read_.count(k))
      throw InputError(where(k) + ": unknown key");
  }
}

} // namespace io
} // namespace edgegrasp
