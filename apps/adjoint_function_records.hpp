#pragma once
/// The case's [[adjoint.function]] records as output functions: the one reader of the Euler,
/// viscous and rotating-frame `rotormdo adjoint` paths, which differ only in the coefficient
/// names they accept.
#include <algorithm>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/errors.hpp"

namespace rmdo::apps {

/// One function per distinct name (in order of first appearance), its terms the entries of that
/// name. Function: {name, terms}; its term type: {coefficient, weight, target, power} and, for
/// the steady functions, `probe` (std::optional of a type with `name`): coefficient = 'probe'
/// sets it to the entry's `probe` key (resolved against [[output.probe]] by the caller);
/// `coefficient_from_name(name, where)` maps a coefficient name or throws InputError naming
/// `where`. `kind` goes into the messages ("" or " of a rotating-frame case"), `example` is the
/// hint printed when there is no entry at all.
template <class Function, class CoefficientFromName>
std::vector<Function> read_adjoint_functions(const Config& cfg, CoefficientFromName coefficient_from_name,
                                             const std::string& kind, const std::string& example) {
  std::vector<Function> out;
  for (const auto& r : cfg.records("adjoint.function")) {
    const auto name = r.get<std::string>("name");
    const std::string where = cfg.source_name() + ":" + std::to_string(r.line) + ": [[adjoint.function]] coefficient" + kind;
    typename decltype(Function::terms)::value_type t;
    const auto coefficient = r.get<std::string>("coefficient");
    RMDO_CHECK((coefficient == "probe") == r.has("probe"), InputError,
               where << ": " << (r.has("probe") ? "key 'probe' is given but coefficient is '" + coefficient + "'"
                                                 : std::string("coefficient = 'probe' needs the key 'probe' (the name "
                                                               "of an [[output.probe]] entry)")));
    bool is_probe = false;
    if constexpr (requires { t.probe->name; }) {  // the steady functions take probe terms
      if (coefficient == "probe") {
        typename decltype(t.probe)::value_type p;
        p.name = r.get<std::string>("probe");
        t.probe = p;
        is_probe = true;
      }
    }
    if (!is_probe) t.coefficient = coefficient_from_name(coefficient, where);
    t.weight = r.get<double>("weight");
    t.target = r.get<double>("target");
    t.power = r.get<double>("power");
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& f) { return f.name == name; });
    if (it == out.end()) {
      out.push_back({name, {}});
      it = out.end() - 1;
    }
    it->terms.push_back(t);
  }
  RMDO_CHECK(!out.empty(), InputError,
             cfg.source_name() << ": [[adjoint.function]]: no output function given (expected at least one entry "
                                  "with name and coefficient" << example << ")");
  return out;
}

}  // namespace rmdo::apps
