// Strict reading of one YAML map into a plain options struct: each read() names a key it knows
// and fills a field only when the key is there; finish() reports any other key as unknown with
// its full path ("physics.timestep"), and a value of the wrong type names its key. The rules of
// every options file (sim options, ROS options). Header-only; not thread-safe (one per file).
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace dualpick::util {

class YamlFields {
 public:
  // `label` and `file` start every error: "LABEL 'FILE': 'KEY' WHAT".
  YamlFields(const YAML::Node& node, std::string path, std::string file, std::string label)
      : node_(node), path_(std::move(path)), file_(std::move(file)), label_(std::move(label)) {
    if (present() && !node_.IsMap()) fail(path_.empty() ? "(top level)" : path_.substr(0, path_.size() - 1), "must be a map");
  }

  template <typename T>
  void read(const std::string& key, T& value) {
    known_.insert(key);
    const YAML::Node field = child(key);
    if (!field.IsDefined() || field.IsNull()) return;
    try {
      value = field.as<T>();
    } catch (const YAML::Exception&) {
      fail(path_ + key, "has the wrong type");
    }
  }

  // A nested map, read by `body` and then checked for unknown keys.
  void section(const std::string& key, const std::function<void(YamlFields&)>& body) {
    known_.insert(key);
    YamlFields sub(child(key), path_ + key + ".", file_, label_);
    body(sub);
    sub.finish();
  }

  // A list of maps, each read by `body` (which sees the element's path, e.g. "groups[1].").
  void list(const std::string& key, const std::function<void(YamlFields&)>& body) {
    known_.insert(key);
    const YAML::Node field = child(key);
    if (!field.IsDefined() || field.IsNull()) return;
    if (!field.IsSequence()) fail(path_ + key, "must be a list");
    for (std::size_t i = 0; i < field.size(); ++i) {
      YamlFields sub(field[i], path_ + key + "[" + std::to_string(i) + "].", file_, label_);
      body(sub);
      sub.finish();
    }
  }

  bool has(const std::string& key) const {
    const YAML::Node field = child(key);
    return field.IsDefined() && !field.IsNull();
  }

  void finish() const {
    if (!present()) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) fail(path_.empty() ? "(top level)" : path_.substr(0, path_.size() - 1), "has a key that is not a name");
      const std::string key = kv.first.Scalar();
      if (!known_.count(key)) fail(path_ + key, "is not a known option");
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(label_ + " '" + file_ + "': '" + key + "' " + what);
  }

 private:
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  // Const lookup: a missing key yields an undefined node instead of inserting one.
  YAML::Node child(const std::string& key) const {
    if (!present() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& node = node_;
    return node[key];
  }

  YAML::Node node_;
  std::string path_, file_, label_;
  std::set<std::string> known_;
};

}  // namespace dualpick::util
