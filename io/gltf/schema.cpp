#include "io/gltf/schema.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <vector>

#include "io/messages.h"

namespace terrell::gltf {

namespace {

// glTF 2.0's properties (the specification's JSON schema) and those of the extensions terrell
// reads, by object type: each key with the type of its value when that is an object (or an
// array of objects, "[]type"), the kind of integer tinygltf converts it to (below), or "" for
// everything else.
//   "#"  an index, read as int: 0 to 2^31 - 1 (the JSON glTF has no -1 for "none")
//   "n"  an enum, count or offset read as int: 0 to 2^31 - 1
//   "z"  a size or offset read as size_t: 0 to 2^53 - 1, the integers a double holds exactly
//   "[]#" an array of indices; "{}#" an object of them (attributes); "[]{}#" an array of those
using Fields = std::map<std::string, std::string>;
const std::map<std::string, Fields>& schema() {
    static const std::map<std::string, Fields> s = {
        {"glTF", {{"asset", "asset"}, {"scene", "#"}, {"scenes", "[]scene"}, {"nodes", "[]node"},
                  {"meshes", "[]mesh"}, {"accessors", "[]accessor"}, {"bufferViews", "[]bufferView"},
                  {"buffers", "[]buffer"}, {"materials", "[]material"}, {"textures", "[]texture"},
                  {"images", "[]image"}, {"samplers", "[]sampler"}, {"cameras", "[]camera"},
                  {"skins", "[]skin"}, {"animations", "[]animation"}, {"extensions", "rootExtensions"},
                  {"extensionsUsed", ""}, {"extensionsRequired", ""}, {"extras", ""}}},
        {"asset", {{"version", ""}, {"minVersion", ""}, {"generator", ""}, {"copyright", ""}}},
        {"scene", {{"nodes", "[]#"}, {"name", ""}}},
        {"node", {{"camera", "#"}, {"children", "[]#"}, {"skin", "#"}, {"matrix", ""}, {"mesh", "#"},
                  {"rotation", ""}, {"scale", ""}, {"translation", ""}, {"weights", ""}, {"name", ""},
                  {"extensions", "nodeExtensions"}}},
        {"mesh", {{"primitives", "[]primitive"}, {"weights", ""}, {"name", ""}}},
        {"primitive", {{"attributes", "{}#"}, {"indices", "#"}, {"material", "#"}, {"mode", "n"},
                       {"targets", "[]{}#"}}},
        {"accessor", {{"bufferView", "#"}, {"byteOffset", "z"}, {"componentType", "n"},
                      {"normalized", ""}, {"count", "z"}, {"type", ""}, {"max", ""}, {"min", ""},
                      {"sparse", "sparse"}, {"name", ""}}},
        {"sparse", {{"count", "n"}, {"indices", "sparseIndices"}, {"values", "sparseValues"}}},
        {"sparseIndices", {{"bufferView", "#"}, {"byteOffset", "n"}, {"componentType", "n"}}},
        {"sparseValues", {{"bufferView", "#"}, {"byteOffset", "n"}}},
        {"bufferView", {{"buffer", "#"}, {"byteOffset", "z"}, {"byteLength", "z"}, {"byteStride", "z"},
                        {"target", "n"}, {"name", ""}}},
        {"buffer", {{"uri", ""}, {"byteLength", "z"}, {"name", ""}}},
        {"material", {{"name", ""}, {"pbrMetallicRoughness", "pbr"}, {"normalTexture", "normalTexture"},
                      {"occlusionTexture", "occlusionTexture"}, {"emissiveTexture", "textureInfo"},
                      {"emissiveFactor", ""}, {"alphaMode", ""}, {"alphaCutoff", ""},
                      {"doubleSided", ""}, {"extensions", "materialExtensions"}}},
        {"pbr", {{"baseColorFactor", ""}, {"baseColorTexture", "textureInfo"}, {"metallicFactor", ""},
                 {"roughnessFactor", ""}, {"metallicRoughnessTexture", "textureInfo"}}},
        {"textureInfo", {{"index", "#"}, {"texCoord", "n"}, {"extensions", "textureExtensions"}}},
        {"textureExtensions", {{"KHR_texture_transform", "textureTransform"}}},
        {"textureTransform", {{"offset", ""}, {"rotation", ""}, {"scale", ""}, {"texCoord", ""}}},
        {"normalTexture", {{"index", "#"}, {"texCoord", "n"}, {"scale", ""}, {"extensions", "textureExtensions"}}},
        {"occlusionTexture", {{"index", "#"}, {"texCoord", "n"}, {"strength", ""}, {"extensions", "textureExtensions"}}},
        {"texture", {{"sampler", "#"}, {"source", "#"}, {"name", ""}}},
        {"image", {{"uri", ""}, {"mimeType", ""}, {"bufferView", "#"}, {"name", ""}}},
        {"sampler", {{"magFilter", "n"}, {"minFilter", "n"}, {"wrapS", "n"}, {"wrapT", "n"}, {"name", ""}}},
        {"camera", {{"orthographic", "orthographic"}, {"perspective", "perspective"}, {"type", ""},
                    {"name", ""}}},
        {"perspective", {{"aspectRatio", ""}, {"yfov", ""}, {"zfar", ""}, {"znear", ""}}},
        {"orthographic", {{"xmag", ""}, {"ymag", ""}, {"zfar", ""}, {"znear", ""}}},
        {"skin", {{"inverseBindMatrices", "#"}, {"skeleton", "#"}, {"joints", "[]#"}, {"name", ""}}},
        {"animation", {{"channels", "[]channel"}, {"samplers", "[]animationSampler"}, {"name", ""}}},
        {"channel", {{"sampler", "#"}, {"target", "channelTarget"}}},
        {"channelTarget", {{"node", "#"}, {"path", ""}}},
        {"animationSampler", {{"input", "#"}, {"interpolation", ""}, {"output", "#"}}},
        // Extensions: only those terrell reads are looked into (others are reported as such).
        {"rootExtensions", {{"KHR_lights_punctual", "lightsExtension"}}},
        {"lightsExtension", {{"lights", "[]light"}}},
        {"light", {{"name", ""}, {"color", ""}, {"intensity", ""}, {"type", ""}, {"range", ""},
                   {"spot", "spot"}}},
        {"spot", {{"innerConeAngle", ""}, {"outerConeAngle", ""}}},
        {"nodeExtensions", {{"KHR_lights_punctual", "nodeLight"}}},
        {"nodeLight", {{"light", ""}}},
        {"materialExtensions", {{"KHR_materials_emissive_strength", "emissiveStrength"},
                                {"KHR_materials_ior", "ior"},
                                {"KHR_materials_specular", "specular"},
                                {"KHR_materials_transmission", "transmission"}}},
        {"specular", {{"specularFactor", ""}, {"specularTexture", "textureInfo"},
                      {"specularColorFactor", ""}, {"specularColorTexture", "textureInfo"}}},
        {"emissiveStrength", {{"emissiveStrength", ""}}},
        {"ior", {{"ior", ""}}},
        {"transmission", {{"transmissionFactor", ""}, {"transmissionTexture", "textureInfo"}}},
    };
    return s;
}

// Every glTF object may carry these; extras and extensions are looked at elsewhere (the extras
// parser; checkExtensions) unless the type lists its extensions above.
bool everywhere(const std::string& key) { return key == "extras" || key == "extensions"; }

size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                               diagonal + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

// The known key a typo most likely meant: one that starts with it ("roughness" for
// roughnessFactor), else the nearest within a third of its length in edits (two at least).
std::string suggestion(const std::string& key, const Fields& known) {
    std::string best;
    size_t bestDistance = std::max<size_t>(2, key.size() / 3) + 1;
    for (const auto& [name, type] : known) {
        if (name.size() > key.size() && name.compare(0, key.size(), key) == 0) return name;
        size_t d = editDistance(key, name);
        if (d < bestDistance) {
            bestDistance = d;
            best = name;
        }
    }
    return best;
}

// Animation channels and samplers are looked into for their indices only: the warnings keep to
// the objects they have always covered, so a file that loaded without a word still does.
bool reportsUnknownKeys(const std::string& type) {
    return type != "channel" && type != "channelTarget" && type != "animationSampler";
}

// A message found in a subtree, its path relative to that subtree's value: ".key" or
// "[i](name)" segments, so that an array item's name, which the JSON may give after the keys
// the message is about, is put in front once the item has been read.
struct Found {
    std::string path, what;
};

struct Report {
    std::vector<Found> warnings;  // in the order the tree walk gave them: keys sorted, depth first
    std::optional<Found> error;   // the first bad integer, in document order
    std::string name;             // the object's "name", when a string
};

void prefix(std::vector<Found>& found, const std::string& segment) {
    for (Found& f : found) f.path.insert(0, segment);
}

void adopt(Report& into, std::optional<Found>&& error, const std::string& segment) {
    if (into.error || !error) return;
    into.error = std::move(error);
    into.error->path.insert(0, segment);
}

struct Malformed {};  // the JSON is not valid: tinygltf says how

// One pass over the JSON text, no tree: the objects glTF's schema covers are read key by key,
// everything else (the 500 KB base64 string of an embedded buffer, extras, arrays of floats) is
// skipped at memchr speed. The text is not validated: a malformed file either throws Malformed
// here or fails in tinygltf's parser, and nothing found in it is reported (see scanSchema).
class Scanner {
public:
    Scanner(const char* begin, const char* end) : p_(begin), end_(end) {}

    Report root() {
        if (peek() != '{') throw Malformed();
        return object("glTF", false);
    }

private:
    const char* p_;
    const char* end_;

    static bool space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

    char peek() {
        while (p_ < end_ && space(*p_)) ++p_;
        if (p_ >= end_) throw Malformed();
        return *p_;
    }

    void expect(char c) {
        if (peek() != c) throw Malformed();
        ++p_;
    }

    // Past the string at p_, without decoding it: a quote ends it unless an odd number of
    // backslashes precede it.
    void skipString() {
        const char* start = ++p_;
        for (;;) {
            const char* q = static_cast<const char*>(std::memchr(p_, '"', size_t(end_ - p_)));
            if (!q) throw Malformed();
            size_t backslashes = 0;
            for (const char* b = q; b > start && b[-1] == '\\'; --b) ++backslashes;
            p_ = q + 1;
            if (backslashes % 2 == 0) return;
        }
    }

    unsigned hex4() {
        if (end_ - p_ < 4) throw Malformed();
        unsigned v = 0;
        for (int i = 0; i < 4; ++i) {
            const char c = *p_++;
            v <<= 4;
            if (c >= '0' && c <= '9') v |= unsigned(c - '0');
            else if (c >= 'a' && c <= 'f') v |= unsigned(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') v |= unsigned(c - 'A' + 10);
            else throw Malformed();
        }
        return v;
    }

    static void appendUtf8(std::string& out, unsigned cp) {
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xF0 | (cp >> 18));
            out += char(0x80 | ((cp >> 12) & 0x3F));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        }
    }

    // The string at p_ decoded as nlohmann decodes it (keys and names: "na\u006de" is "name").
    std::string string() {
        if (peek() != '"') throw Malformed();
        ++p_;
        std::string out;
        for (;;) {
            if (p_ >= end_) throw Malformed();
            const char c = *p_++;
            if (c == '"') return out;
            if (c != '\\') {
                out += c;
                continue;
            }
            if (p_ >= end_) throw Malformed();
            switch (const char e = *p_++) {
            case '"': case '\\': case '/': out += e; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                unsigned cp = hex4();
                if (cp >= 0xD800 && cp <= 0xDBFF) {
                    if (end_ - p_ < 2 || p_[0] != '\\' || p_[1] != 'u') throw Malformed();
                    p_ += 2;
                    const unsigned low = hex4();
                    if (low < 0xDC00 || low > 0xDFFF) throw Malformed();
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                    throw Malformed();
                }
                appendUtf8(out, cp);
                break;
            }
            default: throw Malformed();
            }
        }
    }

    // Past the value at p_: strings skipped whole, brackets counted.
    void skipValue() {
        const char c = peek();
        if (c == '"') return skipString();
        if (c == '{' || c == '[') {
            size_t depth = 0;
            while (p_ < end_) {
                const char ch = *p_;
                if (ch == '"') {
                    skipString();
                    continue;
                }
                ++p_;
                if (ch == '{' || ch == '[') {
                    ++depth;
                } else if (ch == '}' || ch == ']') {
                    if (--depth == 0) return;
                }
            }
            throw Malformed();
        }
        const char* start = p_;
        while (p_ < end_ && !space(*p_) && *p_ != ',' && *p_ != ']' && *p_ != '}') ++p_;
        if (p_ == start) throw Malformed();
    }

    // The value at p_ as written, for a message: one line, at most 40 characters.
    std::string writtenFrom(const char* start) const {
        std::string s(start, size_t(p_ - start));
        for (char& c : s)
            if (space(c)) c = ' ';
        if (s.size() > 40) s = s.substr(0, 37) + "...";
        return s;
    }

    // tinygltf converts the number with a cast, and reads only what nlohmann parsed as an
    // integer: a fraction or exponent makes the property absent, a negative size_t likewise,
    // and anything past the type's range wraps (4294967296 is index 0). So the number is
    // checked as written, as a double, before tinygltf sees it.
    void integer(char kind, const std::string& where, Report& r) {
        const char c = peek();
        const char* start = p_;
        const bool number = c == '-' || (c >= '0' && c <= '9');
        if (number)
            while (p_ < end_ && (std::isdigit(static_cast<unsigned char>(*p_)) || *p_ == '-' ||
                                 *p_ == '+' || *p_ == '.' || *p_ == 'e' || *p_ == 'E'))
                ++p_;
        else
            skipValue();
        const double max = kind == 'z' ? 9007199254740991.0 : 2147483647.0;
        double value = HUGE_VAL;  // from_chars leaves it so when out of range
        if (number) std::from_chars(start, p_, value);
        const bool plain = number && std::find_if(start, p_, [](char ch) {
                                         return ch == '.' || ch == 'e' || ch == 'E';
                                     }) == p_;
        if (plain && c != '-' && value <= max) return;
        if (r.error) return;
        const std::string written = writtenFrom(start);
        std::string reason = std::string("must be an integer ") + (kind == '#' ? "index " : "") +
                             "from 0 to " + (kind == 'z' ? "9007199254740991" : "2147483647");
        if (number && !plain && value >= 0 && value <= max && value == std::floor(value))
            reason += ", written without a fraction or exponent (tinygltf reads no other)";
        r.error = Found{where, written + ": " + reason};
    }

    // An array ("[]#") or object ("{}#") of integers, each checked as above.
    void integers(const std::string& kind, const std::string& where, Report& r) {
        const bool array = kind[0] == '[';
        const char open = array ? '[' : '{', close = array ? ']' : '}';
        const std::string element = kind.substr(2);
        if (peek() != open) {
            const char* start = p_;
            skipValue();
            if (!r.error)
                r.error = Found{where, writtenFrom(start) + ": must be " +
                                           (array ? "an array" : "an object") + " of " +
                                           (element == "#" ? "integer indices" : "objects of integer indices")};
            return;
        }
        ++p_;
        if (peek() == close) {
            ++p_;
            return;
        }
        for (size_t i = 0;; ++i) {
            std::string at = where;
            if (array) {
                at = indexed(where.c_str(), i, "");
            } else {
                at += "." + string();
                expect(':');
            }
            if (element == "#") integer('#', at, r);
            else integers(element, at, r);
            const char next = peek();
            ++p_;
            if (next == close) return;
            if (next != ',') throw Malformed();
        }
    }

    // The object at p_ (a '{'), of schema type `type`.
    Report object(const std::string& type, bool inExtension) {
        const Fields& fields = schema().at(type);
        Report r;
        // By key, as nlohmann's tree holds them: sorted, and the last of a repeated key wins.
        std::map<std::string, std::vector<Found>> byKey;
        auto keep = [&](const std::string& key, std::vector<Found>&& found) {
            if (found.empty()) byKey.erase(key);
            else byKey[key] = std::move(found);
        };
        expect('{');
        if (peek() == '}') {
            ++p_;
            return r;
        }
        for (;;) {
            const std::string key = string();
            expect(':');
            const std::string at = "." + key;
            auto f = fields.find(key);
            if (f == fields.end()) {
                // Extension names are checkExtensions' to report; extras are the extras parser's.
                if (!everywhere(key) && type.find("Extensions") == std::string::npos &&
                    reportsUnknownKeys(type)) {
                    std::string hint = suggestion(key, fields);
                    keep(key, {Found{at, "unknown glTF property, ignored" +
                                             (hint.empty() ? std::string()
                                                           : " (did you mean " + terrell::quoted(hint) + "?)")}});
                }
                skipValue();
            } else if (const std::string& kind = f->second; kind.empty()) {
                if (key == "name") {
                    r.name.clear();
                    if (peek() == '"') r.name = string();
                    else skipValue();
                } else {
                    skipValue();
                }
            } else if (kind == "#" || kind == "n" || kind == "z") {
                // Extensions are read from their JSON text by the extras parser, which checks
                // their numbers itself (io/gltf/json.h); tinygltf converts none of them.
                if (inExtension) skipValue();
                else integer(kind[0], at, r);
            } else if (kind.back() == '#') {
                if (inExtension) skipValue();
                else integers(kind, at, r);
            } else if (kind.compare(0, 2, "[]") == 0) {
                if (peek() != '[') {
                    skipValue();
                    keep(key, {});  // a repeated key's earlier array is gone from the tree too
                } else {
                    const std::string element = kind.substr(2);
                    std::vector<Found> found;
                    ++p_;
                    if (peek() == ']') {
                        ++p_;
                    } else {
                        for (size_t i = 0;; ++i) {
                            if (peek() == '{') {
                                Report item = object(element, inExtension);
                                const std::string segment = indexed(at.c_str(), i, item.name);
                                prefix(item.warnings, segment);
                                for (Found& w : item.warnings) found.push_back(std::move(w));
                                adopt(r, std::move(item.error), segment);
                            } else {
                                skipValue();
                            }
                            const char next = peek();
                            ++p_;
                            if (next == ']') break;
                            if (next != ',') throw Malformed();
                        }
                    }
                    keep(key, std::move(found));
                }
            } else if (peek() == '{') {
                Report child = object(kind, inExtension || kind.find("Extensions") != std::string::npos);
                prefix(child.warnings, at);
                keep(key, std::move(child.warnings));
                adopt(r, std::move(child.error), at);
            } else {
                skipValue();
                keep(key, {});
            }
            const char next = peek();
            ++p_;
            if (next == '}') break;
            if (next != ',') throw Malformed();
        }
        for (auto& [key, found] : byKey)
            for (Found& w : found) r.warnings.push_back(std::move(w));
        return r;
    }
};

}  // namespace

std::vector<UnknownProperty> scanSchema(const SceneFile& file, const Diagnostics& d) {
    const unsigned char* json = file.bytes.data();
    size_t size = file.bytes.size();
    if (file.glb) {
        if (size < 20) return {};
        uint32_t chunk = uint32_t(json[12]) | (uint32_t(json[13]) << 8) | (uint32_t(json[14]) << 16) |
                         (uint32_t(json[15]) << 24);
        size = std::min<size_t>(chunk, size - 20);
        json += 20;
    }
    const char* begin = reinterpret_cast<const char*>(json);
    const char* end = begin + size;
    // nlohmann, and so tinygltf, skips a UTF-8 byte order mark.
    if (size >= 3 && std::memcmp(begin, "\xEF\xBB\xBF", 3) == 0) begin += 3;
    Report r;
    try {
        r = Scanner(begin, end).root();
    } catch (const Malformed&) {
        return {};  // tinygltf will say what is wrong with it
    }
    if (r.error) {
        // The scanner does not validate: the error is the file's only if its JSON is valid;
        // otherwise tinygltf's parse error is the one to report. Only a bad file pays for this.
        if (!nlohmann::json::accept(json, json + size)) return {};
        d.fail(r.error->path.substr(1), r.error->what);
    }
    std::vector<UnknownProperty> out;
    out.reserve(r.warnings.size());
    for (Found& w : r.warnings) out.push_back({w.path.substr(1), std::move(w.what)});
    return out;
}

}  // namespace terrell::gltf
