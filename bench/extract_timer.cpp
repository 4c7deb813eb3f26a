// ptet_extract_timer: how long opening an existing archive and extracting some of its levels
// takes (open_archive + Archive::extract, what ptet_bench times), without simplifying anything
// first; for measuring the reader alone, two builds taking turns on the same archive.
//
// usage: ptet_extract_timer ARCHIVE TETS... [--repeat R]
//   for each TETS, the smallest level with at least that many tets (the finest if none): its
//   route (stored, replay from a level, cut from a level) and the median and range of R runs
//   (default 7) after one untimed run. The runs of the levels take turns, run after run. As in
//   ptet_bench, glibc keeps freed memory (no heap trimming): whether a run pays for faulting its
//   memory in again then does not depend on what the run before it freed.
#include "bench/measure.h"
#include "format/archive.h"

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

const char* route_name(ptet::LevelRoute::Kind kind) {
    switch (kind) {
    case ptet::LevelRoute::stored: return "stored";
    case ptet::LevelRoute::replay: return "replay from";
    case ptet::LevelRoute::cut: return "cut from";
    }
    return "?";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace ptet;
    std::string path;
    std::vector<long long> wanted;
    int repeat = 7;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--repeat" && i + 1 < argc) {
            repeat = std::atoi(argv[++i]);
        } else if (path.empty()) {
            path = a;
        } else {
            wanted.push_back(std::atoll(a.c_str()));
        }
    }
    if (path.empty() || wanted.empty() || repeat < 1) {
        std::fprintf(stderr, "usage: ptet_extract_timer ARCHIVE TETS... [--repeat R]\n");
        return 2;
    }
    ::mallopt(M_MMAP_THRESHOLD, 1 << 30);
    ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
    try {
        std::vector<std::size_t> levels;
        {
            const Archive archive = open_archive(path);
            for (long long t : wanted) levels.push_back(archive.level_with_tets(t));
            for (std::size_t level : levels) (void)archive.extract(level);  // untimed: file cache, pages
        }
        std::vector<std::vector<double>> ms(levels.size());
        std::vector<std::size_t> tets(levels.size());
        for (int r = 0; r < repeat; ++r) {
            for (std::size_t k = 0; k < levels.size(); ++k) {
                bench::Stopwatch clock;
                const Archive archive = open_archive(path);
                const TetMesh mesh = archive.extract(levels[k]);
                ms[k].push_back(clock.ms());
                tets[k] = mesh.tets.size();
            }
        }
        const Archive archive = open_archive(path);
        for (std::size_t k = 0; k < levels.size(); ++k) {
            LevelRoute route = archive.route_to(levels[k]);
            const bool finest = levels[k] == archive.finest_level();
            // The finest level in the input's order is stored, or replayed from the base: the
            // input's tet order is coded against every split before.
            if (finest && route.kind != LevelRoute::stored) route = {LevelRoute::replay, 0};
            std::printf("level %zu (%zu tets)%s: %s", levels[k], tets[k], finest ? ", the finest in the input's order" : "",
                        route_name(route.kind));
            if (route.kind != LevelRoute::stored) std::printf(" %zu", route.from);
            std::printf(": %.1f ms (median of %d; %.1f to %.1f)\n", bench::median(ms[k]), repeat,
                        *std::min_element(ms[k].begin(), ms[k].end()), *std::max_element(ms[k].begin(), ms[k].end()));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
