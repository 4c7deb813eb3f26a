// Writes every target's seed inputs to DIR/<target>/seed-<i>, the corpus libFuzzer starts from.
#include "tools/fuzz/fuzz_targets.h"

#include <filesystem>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: ptet_fuzz_seeds DIR\n";
        return 1;
    }
    for (const auto& target : ptet::fuzz::targets()) {
        const std::filesystem::path dir = std::filesystem::path(argv[1]) / target.name;
        std::filesystem::create_directories(dir);
        int i = 0;
        for (const auto& seed : target.seeds()) {
            std::ofstream out(dir / ("seed-" + std::to_string(i++)), std::ios::binary);
            out.write(reinterpret_cast<const char*>(seed.data()), static_cast<std::streamsize>(seed.size()));
        }
        std::cout << dir.string() << ": " << i << " seeds\n";
    }
    return 0;
}
