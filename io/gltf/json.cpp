#include "io/gltf/json.h"

#include <nlohmann/json.hpp>

namespace terrell::gltf {

namespace {

JsonValue fromNlohmann(const nlohmann::json& j) {
    switch (j.type()) {
    case nlohmann::json::value_t::boolean: return JsonValue(j.get<bool>());
    // Integers as doubles, exactly up to 2^53 and rounded beyond: their range is checked as a
    // double by whoever reads them.
    case nlohmann::json::value_t::number_integer: return JsonValue(double(j.get<int64_t>()));
    case nlohmann::json::value_t::number_unsigned: return JsonValue(double(j.get<uint64_t>()));
    case nlohmann::json::value_t::number_float: return JsonValue(j.get<double>());
    case nlohmann::json::value_t::string: return JsonValue(j.get<std::string>());
    case nlohmann::json::value_t::array: {
        JsonValue::Array a;
        a.reserve(j.size());
        for (const auto& e : j) a.push_back(fromNlohmann(e));
        return JsonValue(std::move(a));
    }
    case nlohmann::json::value_t::object: {
        JsonValue::Object o;
        for (const auto& [key, e] : j.items()) o.emplace(key, fromNlohmann(e));
        return JsonValue(std::move(o));
    }
    default: return JsonValue();  // null; binary and discarded never come from JSON text
    }
}

}  // namespace

JsonValue jsonOf(const std::string& storedJson) {
    if (storedJson.empty()) return JsonValue();
    // tinygltf wrote it from JSON it had parsed: it parses.
    nlohmann::json j = nlohmann::json::parse(storedJson, nullptr, false);
    return j.is_discarded() ? JsonValue() : fromNlohmann(j);
}

}  // namespace terrell::gltf
