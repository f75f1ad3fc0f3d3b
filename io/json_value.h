// A JSON value free of any parser's types: what the extras parser (io/extras.h) reads, so that
// the glTF loader, a Python module and a Blender add-on check the same `extras` with the same
// messages. Each front end converts its own tree once (io/gltf/json.h for tinygltf).
//
// Object members are kept in key order (std::map), as tinygltf keeps them: the order in which
// the parser visits them — which of two spectrum kinds a message names first, the order of the
// unknown-key warnings — is the same whatever order the source wrote them in.
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace terrell {

class JsonValue {
public:
    using Array = std::vector<JsonValue>;
    using Object = std::map<std::string, JsonValue>;
    enum class Type { Null, Bool, Number, String, Array, Object };

    JsonValue() = default;  // null
    explicit JsonValue(bool b) : type_(Type::Bool), bool_(b) {}
    explicit JsonValue(double x) : type_(Type::Number), number_(x) {}
    explicit JsonValue(int x) : JsonValue(double(x)) {}
    explicit JsonValue(std::string s) : type_(Type::String), string_(std::move(s)) {}
    explicit JsonValue(const char* s) : JsonValue(std::string(s)) {}
    explicit JsonValue(Array a) : type_(Type::Array), array_(std::move(a)) {}
    explicit JsonValue(Object o) : type_(Type::Object), object_(std::move(o)) {}

    Type type() const { return type_; }
    bool isNull() const { return type_ == Type::Null; }
    bool isBool() const { return type_ == Type::Bool; }
    bool isNumber() const { return type_ == Type::Number; }
    bool isString() const { return type_ == Type::String; }
    bool isArray() const { return type_ == Type::Array; }
    bool isObject() const { return type_ == Type::Object; }

    // The value of the type asked for; false, 0, "" or empty for a value of another type.
    bool asBool() const { return bool_; }
    double asNumber() const { return number_; }
    const std::string& asString() const { return string_; }
    const Array& asArray() const { return array_; }
    const Object& asObject() const { return object_; }

    // Array element i, or null past the end (or for a value that is not an array).
    size_t size() const { return array_.size(); }
    const JsonValue& operator[](size_t i) const { return i < array_.size() ? array_[i] : null(); }
    // Object member `key`, or null when absent (or for a value that is not an object).
    bool has(const std::string& key) const { return object_.count(key) != 0; }
    const JsonValue& operator[](const std::string& key) const {
        auto it = object_.find(key);
        return it == object_.end() ? null() : it->second;
    }

private:
    static const JsonValue& null() {
        static const JsonValue value;
        return value;
    }

    Type type_ = Type::Null;
    bool bool_ = false;
    double number_ = 0.0;
    std::string string_;
    Array array_;
    Object object_;
};

}  // namespace terrell
