/**
 * \file strict_yaml.h
 * \brief Strict reading of YAML mappings: unknown keys, duplicates, wrong types and
 * values out of range are errors naming the file and the key path (never a silent
 * default).
 */
#pragma once

#include <edgegrasp/io/config_error.h>

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace edgegrasp {
namespace io {

/** One YAML mapping being read. Call done() after the last get to reject unknown keys.
 */
class StrictMap {
public:
  /** Throws InputError when `node` is not a mapping or has a duplicate key. */
  StrictMap(const YAML::Node& node, std::string file, std::string path);

  bool
  has(const std::string& key) const;
  /** True when `key` is present and null (`key: null` or `key:`); the key counts as
   * read. */
  bool
  isNull(const std::string& key);

  /** Reads a number in [lo, hi]; `fallback` is kept when the key is absent and
   * optional. */
  double
  number(const std::string& key, double lo, double hi,
         const double* fallback = nullptr);
  int
  integer(const std::string& key, int lo, int hi, const int* fallback = nullptr);
  bool
  boolean(const std::string& key, const bool* fallback = nullptr);
  std::string
  text(const std::string& key, const std::string* fallback = nullptr);
  /** A sequence of exactly n numbers. */
  std::vector<double>
  numbers(const std::string& key, std::size_t n,
          const std::vector<double>* fallback = nullptr);
  /** A nested mapping; absent → a mapping with no keys when optional. */
  StrictMap
  map(const std::string& key, bool optional = false);
  /** A sequence of mappings. */
  std::vector<StrictMap>
  maps(const std::string& key, bool optional = false);

  /** Throws on any key that no get asked for. */
  void
  done() const;

  const std::string&
  file() const
  {
    return file_;
  }
  /** "file: key 'a.b'" prefix for messages. */
  std::string
  where(const std::string& key) const;

private:
  std::optional<YAML::Node>
  find(const std::string& key, bool required);
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> read_;
};

/** Largest YAML file read (bytes): profiles and scenes are a few hundred. */
constexpr std::size_t kMaxYamlBytes = 1 << 20;

/** Load a YAML file whose top level is a mapping (one document). InputError names the
 * file, and the line where there is one: a missing, special or oversized file, invalid
 * YAML, a second document. */
YAML::Node
loadYamlFile(const std::string& path);

/** The same from text in memory; `name` is used in messages. */
YAML::Node
parseYamlText(const std::string& name, const std::string& text);

} // namespace io
} // namespace edgegrasp
