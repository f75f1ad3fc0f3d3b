#include "io/gltf/json.h"

namespace terrell::gltf {

JsonValue jsonOf(const tinygltf::Value& v) {
    if (v.IsNumber()) return JsonValue(v.GetNumberAsDouble());
    if (v.IsBool()) return JsonValue(v.Get<bool>());
    if (v.IsString()) return JsonValue(v.Get<std::string>());
    if (v.IsArray()) {
        JsonValue::Array a;
        a.reserve(v.ArrayLen());
        for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(jsonOf(v.Get(int(i))));
        return JsonValue(std::move(a));
    }
    if (v.IsObject()) {
        JsonValue::Object o;
        for (const auto& kv : v.Get<tinygltf::Value::Object>())
            o.emplace(kv.first, jsonOf(kv.second));
        return JsonValue(std::move(o));
    }
    // Null, and BINARY, which tinygltf's JSON parser never produces.
    return JsonValue();
}

}  // namespace terrell::gltf
