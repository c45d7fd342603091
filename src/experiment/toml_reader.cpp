// cargoslip experiment: the strict TOML table reader (see toml_reader.h).
#include "experiment/toml_reader.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace cs::experiment {

toml::table parse_toml(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "experiment file = " << source_name << ": malformed TOML at line " << e.source().begin.line << ", column "
       << e.source().begin.column << ": " << e.description();
    throw InputError(os.str());
  }
}

std::string canonical_toml(const std::string& text, const std::string& source_name) {
  const toml::table t = parse_toml(text, source_name);
  std::ostringstream os;
  os << toml::toml_formatter{t, toml::format_flags::none};
  return os.str();
}

std::string describe(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.as_string()->get() << '"';
  } else if (n.is_table()) {
    os << "{table}";
  } else if (n.is_array()) {
    os << toml::toml_formatter{*n.as_array(), toml::format_flags::none};
  } else {
    n.visit([&](auto&& v) {
      if constexpr (toml::is_value<decltype(v)>) os << v.get();
    });
  }
  return os.str();
}

TableReader::TableReader(const toml::table& t, std::string prefix) : t_(t), prefix_(std::move(prefix)) {}

std::string TableReader::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

bool TableReader::has(const std::string& key) const { return t_.contains(key); }

bool TableReader::is_string(const std::string& key) const {
  const toml::node* n = t_.get(key);
  return n && n->is_string();
}

std::vector<std::string> TableReader::keys() const {
  std::vector<std::string> k;
  for (auto&& [key, v] : t_) k.emplace_back(key.str());
  return k;
}

const toml::node& TableReader::need(const std::string& key) {
  const toml::node* n = t_.get(key);
  if (!n) throw InputError(path(key) + " = (missing): required key not found");
  used_.insert(key);
  return *n;
}

static double as_number(const toml::node& n, const std::string& p) {
  if (auto* f = n.as_floating_point()) {
    double v = f->get();
    require(std::isfinite(v), p, v, "must be a finite number");
    return v;
  }
  if (auto* i = n.as_integer()) return static_cast<double>(i->get());
  throw InputError(p + " = " + describe(n) + ": must be a number");
}

double TableReader::number(const std::string& key) { return as_number(need(key), path(key)); }

double TableReader::number_or(const std::string& key, double fallback) {
  return has(key) ? number(key) : fallback;
}

std::int64_t TableReader::integer(const std::string& key) {
  const toml::node& n = need(key);
  if (auto* i = n.as_integer()) return i->get();
  throw InputError(path(key) + " = " + describe(n) + ": must be an integer");
}

std::string TableReader::string(const std::string& key) {
  const toml::node& n = need(key);
  if (auto* s = n.as_string()) return s->get();
  throw InputError(path(key) + " = " + describe(n) + ": must be a string");
}

std::string TableReader::string_or(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

bool TableReader::boolean(const std::string& key) {
  const toml::node& n = need(key);
  if (auto* b = n.as_boolean()) return b->get();
  throw InputError(path(key) + " = " + describe(n) + ": must be true or false");
}

static std::vector<double> numbers(const toml::node& n, const std::string& p, std::size_t count) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != count)
    throw InputError(p + " = " + describe(n) + ": must be an array of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(as_number(*a->get(i), p + "[" + std::to_string(i) + "]"));
  return out;
}

dem::Vec3 TableReader::vec3(const std::string& key) {
  auto v = numbers(need(key), path(key), 3);
  return dem::Vec3(v[0], v[1], v[2]);
}

std::array<double, 2> TableReader::pair(const std::string& key) {
  auto v = numbers(need(key), path(key), 2);
  return {v[0], v[1]};
}

std::vector<std::string> TableReader::strings(const std::string& key) {
  const toml::node& n = need(key);
  const toml::array* a = n.as_array();
  if (!a) throw InputError(path(key) + " = " + describe(n) + ": must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node* e = a->get(i);
    if (!e->is_string())
      throw InputError(path(key) + "[" + std::to_string(i) + "] = " + describe(*e) + ": must be a string");
    out.push_back(e->as_string()->get());
  }
  return out;
}

std::vector<std::string> TableReader::strings_or(const std::string& key, std::vector<std::string> fallback) {
  return has(key) ? strings(key) : fallback;
}

TableReader TableReader::table(const std::string& key) {
  const toml::node& n = need(key);
  if (auto* t = n.as_table()) return TableReader(*t, path(key));
  throw InputError(path(key) + " = " + describe(n) + ": must be a table ([" + path(key) + "])");
}

void TableReader::finish() const {
  for (auto&& [key, v] : t_) {
    std::string k(key.str());
    if (!used_.count(k)) throw InputError(path(k) + " = " + describe(v) + ": unknown key");
  }
}

std::string vec_text(const dem::Vec3& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void require_positive(double v, const std::string& key) { require(v > 0, key, v, "must be positive"); }

}  // namespace cs::experiment
