#include "core/config_parse.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <toml.hpp>

#include "core/config_pattern.hpp"
#include "core/did_you_mean.hpp"
#include "core/errors.hpp"

namespace rmdo {

namespace {

using TomlValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

/// "a number", "an array of 3 numbers", ... : what a key of this spec must be.
std::string expected_text(const KeySpec& spec, const std::string& section) {
  switch (spec.type) {
    case KeyType::boolean: return "a boolean (true or false)";
    case KeyType::integer: return "an integer";
    case KeyType::real: return "a number";
    case KeyType::string: return "a string";
    case KeyType::choice: return "a string (one of: " + join(spec.choices) + ")";
    case KeyType::real_array:
      return spec.array_size ? "an array of " + std::to_string(*spec.array_size) + " numbers"
                             : std::string("an array of numbers");
    case KeyType::table_array: return "an array of tables ([[" + section + "." + spec.name + "]])";
  }
  return "?";
}

/// "a string (\"abc\")": what a TOML value is, for type errors.
std::string describe(const TomlValue& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return std::string("a boolean (") + (v.as_boolean() ? "true" : "false") + ")";
    case toml::value_t::integer: return "an integer (" + std::to_string(v.as_integer()) + ")";
    case toml::value_t::floating: return "a floating-point number (" + format_real(v.as_floating()) + ")";
    case toml::value_t::string: return "a string (" + format_toml(ScalarValue(v.as_string().str)) + ")";
    case toml::value_t::array: return "an array";
    case toml::value_t::table: return "a table";
    case toml::value_t::offset_datetime:
    case toml::value_t::local_datetime:
    case toml::value_t::local_date:
    case toml::value_t::local_time: return "a date/time";
    case toml::value_t::empty: return "nothing";
  }
  return "?";
}

/// How a value shows inside a message: numbers bare, strings in single quotes.
std::string shown(const ScalarValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return "'" + *s + "'";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return format_real(*d);
  return format_toml(v);
}

struct Problem {
  int group = 0;           // 0: the file, 1: --set arguments (reported after the file's)
  std::uint32_t line = 0;  // 0: no line (sorted last within the file)
  std::size_t seq = 0;
  std::string text;
};

/// Collects values and problems; turns them into a Config or one InputError.
class ConfigBuilder {
 public:
  ConfigBuilder(std::shared_ptr<const ConfigSchema> schema, std::string source)
      : schema_(std::move(schema)), source_(std::move(source)) {}

  ConfigBuilder(const Config& base)
      : schema_(base.schema_ptr()), source_(base.source_name()), entries_(base.entries()) {}

  void ingest_toml(const TomlValue& root);
  void ingest_override(const std::string& arg);
  void fill_defaults_and_check_required();
  void check_cross_key_rules();
  Config finish();

 private:
  std::string at(std::uint32_t line) const {
    return line ? source_ + ":" + std::to_string(line) + ": " : source_ + ": ";
  }
  void problem(int group, std::uint32_t line, std::string text) {
    problems_.push_back(Problem{group, line, problems_.size(), std::move(text)});
  }
  void file_problem(std::uint32_t line, const std::string& text) { problem(0, line, at(line) + text); }

  void ingest_section(const SectionSpec& section, const TomlValue& table);
  std::optional<ScalarValue> convert_scalar(const KeySpec& spec, const std::string& label,
                                            const TomlValue& v);
  std::optional<std::vector<ConfigRecord>> convert_records(const KeySpec& spec, const SectionSpec& section,
                                                           const TomlValue& v);
  std::optional<ScalarValue> parse_override_value(const KeySpec& spec, const std::string& text,
                                                  std::string& why) const;
  std::optional<std::string> check_value(const KeySpec& spec, const ScalarValue& value) const;

  std::shared_ptr<const ConfigSchema> schema_;
  std::string source_;
  std::map<std::string, Config::Entry> entries_;
  std::map<std::string, std::uint32_t> section_lines_;
  std::set<std::string> invalid_;  // given but rejected, or misspelt and suggested: not reported as missing
  std::vector<Problem> problems_;
};

std::optional<std::string> ConfigBuilder::check_value(const KeySpec& spec, const ScalarValue& value) const {
  if (const auto* d = std::get_if<double>(&value)) {
    if (!std::isfinite(*d)) return "= " + format_real(*d) + " must be finite";
    if (!spec.range.contains(*d)) {
      return "= " + format_real(*d) + " is outside the allowed range " + spec.range.to_string();
    }
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    if (!spec.range.contains(static_cast<double>(*i))) {
      return "= " + std::to_string(*i) + " is outside the allowed range " + spec.range.to_string();
    }
  } else if (const auto* a = std::get_if<std::vector<double>>(&value)) {
    if (spec.array_size && a->size() != *spec.array_size) {
      return "must have " + std::to_string(*spec.array_size) + " elements, got " + std::to_string(a->size());
    }
    for (std::size_t k = 0; k < a->size(); ++k) {
      const double x = (*a)[k];
      if (!std::isfinite(x)) return "element " + std::to_string(k + 1) + " = " + format_real(x) + " must be finite";
      if (!spec.range.contains(x)) {
        return "element " + std::to_string(k + 1) + " = " + format_real(x) + " is outside the allowed range " +
               spec.range.to_string();
      }
    }
  } else if (const auto* s = std::get_if<std::string>(&value)) {
    if (spec.type == KeyType::choice &&
        std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end()) {
      std::string why = "= '" + *s + "' is not one of: " + join(spec.choices);
      if (auto near = closest_match(*s, spec.choices)) why += "; did you mean '" + *near + "'?";
      return why;
    }
    if (!spec.pattern.empty() && !detail::matches_pattern(*s, spec.pattern)) {
      return "= '" + *s + "' must be " + spec.pattern_description;
    }
  }
  return std::nullopt;
}

std::optional<ScalarValue> ConfigBuilder::convert_scalar(const KeySpec& spec, const std::string& label,
                                                         const TomlValue& v) {
  const std::uint32_t line = v.location().line();
  std::optional<ScalarValue> out;
  switch (spec.type) {
    case KeyType::boolean:
      if (v.is_boolean()) out = v.as_boolean();
      break;
    case KeyType::integer:
      if (v.is_integer()) out = static_cast<std::int64_t>(v.as_integer());
      break;
    case KeyType::real:
      if (v.is_floating()) out = v.as_floating();
      if (v.is_integer()) out = static_cast<double>(v.as_integer());
      break;
    case KeyType::string:
    case KeyType::choice:
      if (v.is_string()) out = v.as_string().str;
      break;
    case KeyType::real_array:
      if (v.is_array()) {
        std::vector<double> a;
        std::size_t k = 0;
        for (const auto& x : v.as_array()) {
          ++k;
          if (x.is_floating()) {
            a.push_back(x.as_floating());
          } else if (x.is_integer()) {
            a.push_back(static_cast<double>(x.as_integer()));
          } else {
            file_problem(line, label + " key '" + spec.name + "' must be " + expected_text(spec, "") +
                                   ", but element " + std::to_string(k) + " is " + describe(x));
            return std::nullopt;
          }
        }
        out = std::move(a);
      }
      break;
    case KeyType::table_array: break;  // handled by convert_records
  }
  if (!out) {
    file_problem(line, label + " key '" + spec.name + "' must be " + expected_text(spec, "") + ", got " +
                           describe(v));
    return std::nullopt;
  }
  if (auto why = check_value(spec, *out)) {
    file_problem(line, label + " key '" + spec.name + "' " + *why);
    return std::nullopt;
  }
  return out;
}

std::optional<std::vector<ConfigRecord>> ConfigBuilder::convert_records(const KeySpec& spec,
                                                                        const SectionSpec& section,
                                                                        const TomlValue& v) {
  const std::string header = "[[" + section.name + "." + spec.name + "]]";
  if (!v.is_array() || std::any_of(v.as_array().begin(), v.as_array().end(),
                                   [](const TomlValue& x) { return !x.is_table(); })) {
    file_problem(v.location().line(), "[" + section.name + "] key '" + spec.name + "' must be " +
                                          expected_text(spec, section.name) + ", got " + describe(v));
    return std::nullopt;
  }
  const auto field_names = [&] {
    std::vector<std::string> names;
    for (const auto& f : spec.fields) names.push_back(f.name);
    return names;
  }();
  std::vector<ConfigRecord> records;
  bool ok = true;
  for (const auto& element : v.as_array()) {
    ConfigRecord record;
    std::set<std::string> rejected;
    record.line = element.location().line();
    for (const auto& [name, x] : element.as_table()) {
      const KeySpec* field = nullptr;
      for (const auto& f : spec.fields) {
        if (f.name == name) field = &f;
      }
      if (!field) {
        std::string text = header + " unknown key '" + name + "'";
        if (auto near = closest_match(name, field_names)) {
          text += "; did you mean '" + *near + "'?";
          rejected.insert(*near);
        } else {
          text += " (valid keys: " + join(field_names) + ")";
        }
        file_problem(x.location().line(), text);
        ok = false;
        continue;
      }
      if (auto value = convert_scalar(*field, header, x)) {
        record.values[name] = std::move(*value);
        record.lines[name] = x.location().line();
      } else {
        rejected.insert(name);
        ok = false;
      }
    }
    for (const auto& f : spec.fields) {
      if (record.values.count(f.name) || rejected.count(f.name)) continue;
      if (f.presence == Presence::defaulted) {
        record.values[f.name] = f.default_value;
      } else if (f.presence == Presence::required) {
        file_problem(record.line, header + " #" + std::to_string(records.size() + 1) +
                                      " missing required key '" + f.name + "'");
        ok = false;
      }
    }
    records.push_back(std::move(record));
  }
  for (const auto& f : spec.fields) {
    if (!f.unique) continue;
    for (std::size_t j = 0; j < records.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        const auto a = records[i].values.find(f.name);
        const auto b = records[j].values.find(f.name);
        if (a == records[i].values.end() || b == records[j].values.end() || a->second != b->second) continue;
        file_problem(records[j].lines.count(f.name) ? records[j].lines[f.name] : records[j].line,
                     header + " key '" + f.name + "' = " + shown(b->second) +
                         " is already used by the block at line " + std::to_string(records[i].line));
        ok = false;
        break;
      }
    }
  }
  if (!ok) return std::nullopt;
  return records;
}

void ConfigBuilder::ingest_section(const SectionSpec& section, const TomlValue& table) {
  const std::string label = "[" + section.name + "]";
  for (const auto& [name, v] : table.as_table()) {
    const KeySpec* spec = section.find(name);
    const std::uint32_t line = v.location().line();
    if (!spec) {
      std::string text = label + " unknown key '" + name + "'";
      if (auto near = closest_match(name, section.key_names())) {
        text += "; did you mean '" + *near + "'?";
        invalid_.insert(section.name + "." + *near);  // the typo line already says what is missing
      } else if (auto elsewhere = schema_->sections_with_key(name); !elsewhere.empty()) {
        text += "; '" + name + "' belongs in [" + elsewhere.front() + "]";
      } else {
        text += " (valid keys: " + join(section.key_names()) + ")";
      }
      file_problem(line, text);
      continue;
    }
    std::optional<ConfigValue> value;
    if (spec->type == KeyType::table_array) {
      if (auto r = convert_records(*spec, section, v)) value = std::move(*r);
    } else if (auto s = convert_scalar(*spec, label, v)) {
      value = std::visit([](auto&& x) -> ConfigValue { return std::move(x); }, std::move(*s));
    }
    if (value) {
      entries_[section.name + "." + name] = Config::Entry{std::move(*value), ValueOrigin::file, line, {}};
    } else {
      invalid_.insert(section.name + "." + name);
    }
  }
}

void ConfigBuilder::ingest_toml(const TomlValue& root) {
  for (const auto& [name, v] : root.as_table()) {
    const std::uint32_t line = v.location().line();
    const SectionSpec* section = schema_->find_section(name);
    if (v.is_table() && section) {
      section_lines_[name] = line;
      ingest_section(*section, v);
      continue;
    }
    if (section) {
      file_problem(line, "[" + name + "] must be a section (a `[" + name + "]` header), got " + describe(v));
      continue;
    }
    if (v.is_table() || v.is_array()) {
      std::string text = "unknown section [" + name + "]";
      if (auto near = closest_match(name, schema_->section_names())) {
        text += "; did you mean [" + *near + "]?";
      } else {
        text += " (valid sections: " + join(schema_->section_names()) + ")";
      }
      file_problem(line, text);
      continue;
    }
    std::string text = "key '" + name + "' is outside any section";
    if (auto owners = schema_->sections_with_key(name); !owners.empty()) {
      text += "; it belongs in [" + owners.front() + "]";
    } else {
      text += "; put it under a [section] header";
    }
    file_problem(line, text);
  }
}

std::optional<ScalarValue> ConfigBuilder::parse_override_value(const KeySpec& spec, const std::string& raw,
                                                               std::string& why) const {
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
  };
  const std::string text = trim(raw);
  auto parse_int = [](const std::string& s) -> std::optional<std::int64_t> {
    std::int64_t x = 0;
    const char* first = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto res = std::from_chars(first, s.data() + s.size(), x);
    if (s.empty() || res.ec != std::errc{} || res.ptr != s.data() + s.size()) return std::nullopt;
    return x;
  };
  auto parse_real = [](const std::string& s) -> std::optional<double> {
    double x = 0;
    const char* first = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto res = std::from_chars(first, s.data() + s.size(), x);
    if (s.empty() || res.ec != std::errc{} || res.ptr != s.data() + s.size()) return std::nullopt;
    return x;
  };
  why = "must be " + expected_text(spec, "") + ", got '" + raw + "'";
  switch (spec.type) {
    case KeyType::boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      return std::nullopt;
    case KeyType::integer:
      if (auto x = parse_int(text)) return *x;
      return std::nullopt;
    case KeyType::real:
      if (auto x = parse_real(text)) return *x;
      return std::nullopt;
    case KeyType::string:
    case KeyType::choice:
      if (text.size() >= 2 && text.front() == '"' && text.back() == '"') return text.substr(1, text.size() - 2);
      return text;
    case KeyType::real_array: {
      std::string body = text;
      if (body.size() >= 2 && body.front() == '[' && body.back() == ']') body = body.substr(1, body.size() - 2);
      std::vector<double> a;
      if (trim(body).empty()) return a;
      std::istringstream is(body);
      std::string item;
      while (std::getline(is, item, ',')) {
        auto x = parse_real(trim(item));
        if (!x) return std::nullopt;
        a.push_back(*x);
      }
      return a;
    }
    case KeyType::table_array: break;
  }
  return std::nullopt;
}

void ConfigBuilder::ingest_override(const std::string& arg) {
  const std::string where = "--set " + arg + ": ";
  const auto eq = arg.find('=');
  const std::string key = eq == std::string::npos ? arg : arg.substr(0, eq);
  const std::string raw = eq == std::string::npos ? std::string{} : arg.substr(eq + 1);
  const auto dot = key.find('.');
  if (eq == std::string::npos || dot == std::string::npos) {
    std::string text = where + "expected section.key=value";
    const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
    const std::string value = raw.empty() ? "VALUE" : raw;
    auto owners = schema_->sections_with_key(name);
    // A section that was named and owns the key is the one meant; otherwise every section that
    // has a key of that name is a candidate (solver.cfl_max and turbulence.cfl_max both exist).
    if (dot != std::string::npos && std::find(owners.begin(), owners.end(), key.substr(0, dot)) != owners.end())
      owners = {key.substr(0, dot)};
    for (std::size_t i = 0; i < owners.size(); ++i)
      text += (i == 0 ? "; did you mean --set " : " or --set ") + owners[i] + "." + name + "=" + value;
    if (!owners.empty()) text += "?";
    problem(1, 0, text);
    return;
  }
  const std::string section_name = key.substr(0, dot);
  const std::string name = key.substr(dot + 1);
  const SectionSpec* section = schema_->find_section(section_name);
  if (!section) {
    std::string text = where + "unknown section [" + section_name + "]";
    if (auto near = closest_match(section_name, schema_->section_names())) {
      text += "; did you mean --set " + *near + "." + name + "=" + raw + "?";
    } else {
      text += " (valid sections: " + join(schema_->section_names()) + ")";
    }
    problem(1, 0, text);
    return;
  }
  const KeySpec* spec = section->find(name);
  if (!spec) {
    std::string text = where + "[" + section_name + "] unknown key '" + name + "'";
    if (auto near = closest_match(name, section->key_names())) {
      text += "; did you mean --set " + section_name + "." + *near + "=" + raw + "?";
    } else if (auto owners = schema_->sections_with_key(name); !owners.empty()) {
      text += "; did you mean --set " + owners.front() + "." + name + "=" + raw + "?";
    } else {
      text += " (valid keys: " + join(section->key_names()) + ")";
    }
    problem(1, 0, text);
    return;
  }
  const std::string label = "[" + section_name + "] key '" + name + "' ";
  if (spec->type == KeyType::table_array) {
    problem(1, 0, where + label + "is an array of tables and cannot be set with --set; edit the case file");
    return;
  }
  std::string why;
  auto value = parse_override_value(*spec, raw, why);
  if (!value) {
    problem(1, 0, where + label + why);
    invalid_.insert(key);
    return;
  }
  if (auto bad = check_value(*spec, *value)) {
    problem(1, 0, where + label + *bad);
    invalid_.insert(key);
    return;
  }
  entries_[key] = Config::Entry{std::visit([](auto&& x) -> ConfigValue { return std::move(x); }, std::move(*value)),
                                ValueOrigin::override_arg, 0, arg};
}

void ConfigBuilder::fill_defaults_and_check_required() {
  for (const auto& section : schema_->sections()) {
    const auto sl = section_lines_.find(section.name);
    const std::uint32_t line = sl == section_lines_.end() ? 0 : sl->second;
    for (const auto& spec : section.keys) {
      const std::string key = section.name + "." + spec.name;
      if (entries_.count(key) || invalid_.count(key)) continue;
      if (spec.type == KeyType::table_array) {
        entries_[key] = Config::Entry{std::vector<ConfigRecord>{}, ValueOrigin::default_value, 0, {}};
      } else if (spec.presence == Presence::defaulted) {
        entries_[key] = Config::Entry{
            std::visit([](const auto& x) -> ConfigValue { return x; }, spec.default_value),
            ValueOrigin::default_value, 0, {}};
      } else if (spec.presence == Presence::required) {
        file_problem(line, "[" + section.name + "] missing required key '" + spec.name + "'");
      }
    }
  }
}

void ConfigBuilder::check_cross_key_rules() {
  for (const auto& section : schema_->sections()) {
    for (const auto& spec : section.keys) {
      const std::string key = section.name + "." + spec.name;
      const auto it = entries_.find(key);
      const bool given = it != entries_.end() && it->second.origin != ValueOrigin::default_value;
      for (const auto& other : spec.conflicts) {
        const auto jt = entries_.find(other);
        if (!given || jt == entries_.end() || jt->second.origin == ValueOrigin::default_value) continue;
        const auto other_where = [&](const Config::Entry& e) {
          return e.origin == ValueOrigin::file ? source_ + ":" + std::to_string(e.line) : "--set " + e.override_text;
        };
        const std::string other_name = other.substr(other.find('.') + 1);
        const std::string text = "[" + section.name + "] key '" + spec.name + "' cannot be given together with '" +
                                 other_name + "' (" + other_where(jt->second) + "); give one of them";
        if (it->second.origin == ValueOrigin::file) {
          file_problem(it->second.line, text);
        } else {
          problem(1, 0, "--set " + it->second.override_text + ": " + text);
        }
      }
      if (spec.required_if && it == entries_.end()) {
        const auto trig = entries_.find(spec.required_if->key);
        if (trig == entries_.end()) continue;
        const auto* value = std::get_if<std::string>(&trig->second.value);
        if (!value || std::find(spec.required_if->values.begin(), spec.required_if->values.end(), *value) ==
                          spec.required_if->values.end()) {
          continue;
        }
        const auto sl = section_lines_.find(section.name);
        const std::uint32_t line = sl != section_lines_.end() ? sl->second : trig->second.line;
        const auto& trig_key = spec.required_if->key;
        const auto dot = trig_key.find('.');
        file_problem(line, "[" + section.name + "] missing key '" + spec.name + "', required when [" +
                               trig_key.substr(0, dot) + "] " + trig_key.substr(dot + 1) + " = '" + *value + "'");
      }
    }
  }
}

Config ConfigBuilder::finish() {
  if (!problems_.empty()) {
    std::stable_sort(problems_.begin(), problems_.end(), [](const Problem& a, const Problem& b) {
      const auto key = [](const Problem& p) {
        return std::tuple(p.group, p.line == 0 ? UINT32_MAX : p.line, p.seq);
      };
      return key(a) < key(b);
    });
    std::string message;
    for (std::size_t i = 0; i < problems_.size(); ++i) message += (i ? "\n" : "") + problems_[i].text;
    throw InputError(message);
  }
  return Config(schema_, source_, std::move(entries_));
}

/// toml11's first message line without its "[error] toml::function: " prefix.
std::string syntax_message(const std::string& what) {
  std::string first = what.substr(0, what.find('\n'));
  const std::string prefix = "[error] ";
  if (first.rfind(prefix, 0) == 0) first = first.substr(prefix.size());
  if (first.rfind("toml::", 0) == 0) {
    const auto colon = first.find(": ");
    if (colon != std::string::npos) first = first.substr(colon + 2);
  }
  return first;
}

}  // namespace

Config parse_config(std::string_view text, std::string source_name, ConfigSchema schema,
                    const std::vector<std::string>& overrides) {
  TomlValue root;
  try {
    std::istringstream is{std::string(text)};
    root = toml::parse<toml::discard_comments, std::map, std::vector>(is, source_name);
  } catch (const toml::syntax_error& e) {
    RMDO_THROW(InputError, source_name << ":" << e.location().line()
                                       << ": TOML syntax error: " << syntax_message(e.what()));
  } catch (const toml::exception& e) {
    RMDO_THROW(InputError, source_name << ":" << e.location().line() << ": " << syntax_message(e.what()));
  } catch (const std::exception& e) {
    RMDO_THROW(InputError, source_name << ": cannot parse as TOML: " << e.what());
  }
  ConfigBuilder builder(std::make_shared<const ConfigSchema>(std::move(schema)), std::move(source_name));
  builder.ingest_toml(root);
  for (const auto& arg : overrides) builder.ingest_override(arg);
  builder.fill_defaults_and_check_required();
  builder.check_cross_key_rules();
  return builder.finish();
}

Config load_config(const std::filesystem::path& file, ConfigSchema schema,
                   const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  RMDO_CHECK(in.good(), IoError, "cannot open case file " << file.string());
  std::ostringstream text;
  text << in.rdbuf();
  RMDO_CHECK(!in.bad(), IoError, "cannot read case file " << file.string());
  return parse_config(text.str(), file.string(), std::move(schema), overrides);
}

Config apply_overrides(const Config& config, const std::vector<std::string>& overrides) {
  ConfigBuilder builder(config);
  for (const auto& arg : overrides) builder.ingest_override(arg);
  builder.check_cross_key_rules();
  return builder.finish();
}

}  // namespace rmdo
