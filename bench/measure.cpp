#include "bench/measure.h"

#include <cerrno>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace ptet::bench {

namespace {

std::uint64_t status_kib(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string prefix = std::string(key) + ":";
    while (std::getline(in, line)) {
        if (line.compare(0, prefix.size(), prefix) == 0) {
            std::istringstream fields(line.substr(prefix.size()));
            std::uint64_t kib = 0;
            fields >> kib;
            return kib;
        }
    }
    return 0;
}

bool write_all(int fd, const void* data, std::size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace

std::uint64_t current_rss_bytes() { return status_kib("VmRSS") * 1024; }
std::uint64_t peak_rss_bytes() { return status_kib("VmHWM") * 1024; }

bool reset_peak_rss() {
    std::ofstream out("/proc/self/clear_refs");
    if (!out) return false;
    out << "5";
    out.flush();
    return static_cast<bool>(out);
}

bool run_in_child_bytes(const std::function<void(void*)>& body, void* result, std::size_t size, std::string& error,
                        double& child_maxrss_bytes) {
    child_maxrss_bytes = 0;
    std::fflush(stdout);
    std::fflush(stderr);
    int fds[2];
    if (::pipe(fds) != 0) {
        error = "pipe failed";
        return false;
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
        error = "fork failed";
        ::close(fds[0]);
        ::close(fds[1]);
        return false;
    }
    if (pid == 0) {
        ::close(fds[0]);
        int code = 0;
        try {
            body(result);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "ptet_bench: child failed: %s\n", e.what());
            code = 3;
        }
        if (code == 0 && !write_all(fds[1], result, size)) code = 4;
        ::close(fds[1]);
        std::fflush(stdout);
        std::fflush(stderr);
        ::_exit(code);
    }
    ::close(fds[1]);
    std::vector<char> buffer(size);
    std::size_t got = 0;
    while (got < size) {
        const ssize_t n = ::read(fds[0], buffer.data() + got, size - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
    }
    ::close(fds[0]);
    int status = 0;
    struct rusage usage {};
    while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
    }
    child_maxrss_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: KiB
    if (WIFSIGNALED(status)) {
        error = "child killed by signal " + std::to_string(WTERMSIG(status));
        return false;
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || got != size) {
        error = "child exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        return false;
    }
    std::memcpy(result, buffer.data(), size);
    return true;
}

}  // namespace ptet::bench
