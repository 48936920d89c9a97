// Declaring config keys. Each layer declares the keys it reads next to the code that reads them, as
// a function returning its key group (a vector of ParamSpec built with the helpers below); the
// registry (parameter_table) is the concatenation of the groups named in all_key_groups(), which
// lives outside config/ (src/registered_keys.cpp), so config/ knows no key of its own.
#pragma once

#include <string>
#include <vector>

#include "stridemap/config/config.hpp"

namespace stridemap {

using KeyGroup = std::vector<ParamSpec>;

ParamSpec number_key(std::string key, std::string units, double def, double lo, double hi, std::string doc);
ParamSpec integer_key(std::string key, double def, double lo, double hi, std::string doc);
ParamSpec string_key(std::string key, std::string def, std::vector<std::string> choices, std::string doc);
// default_text is documentation only: a vector key has no default value, it is read with has().
ParamSpec vector_key(std::string key, std::string units, std::string default_text, double lo, double hi,
                     std::string doc);
ParamSpec string_list_key(std::string key, std::string default_text, std::vector<std::string> choices,
                          std::string doc);
// The key has no default: reading it unset is an error or its reader supplies a model-dependent value.
ParamSpec without_default(ParamSpec spec);
// Every config file must set the key (Config::from_file; a text or a --set config may leave it at its default).
ParamSpec required_in_file(ParamSpec spec);
// The key bounds the run (a compute budget), not its results: left out of fingerprints.
ParamSpec limits_only(ParamSpec spec);

// "key=value" lines, one per key of the groups in their order, each with the config's value or its
// default: the text a resumable run's fingerprint hashes, so that exactly the keys the run reads can
// invalidate its journal.
std::string effective_text(const Config& config, const std::vector<KeyGroup>& groups);

// Every registered key group, in the order of `stridemap keys` and docs/config.md.
std::vector<KeyGroup> all_key_groups();

}  // namespace stridemap
