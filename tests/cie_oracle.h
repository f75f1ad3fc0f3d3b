// The CIE tables of data/, read here without the library, and colour integrated over them at
// 1 nm: the independent oracle of the spectral and star tests.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "util/data_path.h"

namespace terrell::test {

// CSV columns keyed by integer nm, read here without the library.
inline std::map<int, std::vector<double>> readCsv(const std::string& file) {
    std::ifstream in(dataPath(file));
    EXPECT_TRUE(bool(in)) << file;
    std::map<int, std::vector<double>> rows;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
        rows[int(std::lround(v[0]))] = std::vector<double>(v.begin() + 1, v.end());
    }
    return rows;
}

inline const std::map<int, std::vector<double>>& cmfCsv() {
    static const auto t = readCsv("cie1931_2deg_360_830_1nm.csv");
    return t;
}
inline const std::map<int, std::vector<double>>& d65Csv() {
    static const auto t = readCsv("cie_illuminant_d65_300_830_1nm.csv");
    return t;
}

struct Tri {
    double x = 0, y = 0, z = 0;
};

// XYZ = (1/Σȳ) Σ f(λ) (x̄, ȳ, z̄) over the 1 nm table.
template <class F>
Tri oneNmXYZ(F f) {
    Tri r;
    double ysum = 0;
    for (const auto& [nm, c] : cmfCsv()) {
        const double v = f(double(nm));
        r.x += v * c[0];
        r.y += v * c[1];
        r.z += v * c[2];
        ysum += c[1];
    }
    r.x /= ysum;
    r.y /= ysum;
    r.z /= ysum;
    return r;
}

}  // namespace terrell::test
