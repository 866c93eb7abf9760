#include "interrupt.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <unistd.h>

namespace {

constexpr int kSlots = 8;
constexpr int kPathMax = 4096;
// Fixed storage, so the signal handler touches no allocator.
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_claimed[kSlots];   // slot taken by a writer
std::atomic<bool> g_used[kSlots];      // slot's path complete: the handler may unlink it

extern "C" void on_interrupt(int signal_number) {
    for (int i = 0; i < kSlots; ++i)
        if (g_used[i].load()) ::unlink(g_paths[i]);
    const char message[] = "interrupted: no image written\n";
    ssize_t ignored = ::write(2, message, sizeof message - 1);
    (void)ignored;
    ::_exit(128 + signal_number);
}

}  // namespace

void install_interrupt_handler() {
    static const bool installed = [] {
        struct sigaction action {};
        action.sa_handler = on_interrupt;
        sigemptyset(&action.sa_mask);
        sigaction(SIGINT, &action, nullptr);
        sigaction(SIGTERM, &action, nullptr);
        return true;
    }();
    (void)installed;
}

ScopedTempFile::ScopedTempFile(std::string path) : path_(std::move(path)) {
    install_interrupt_handler();
    if (path_.size() >= kPathMax) return;
    for (int i = 0; i < kSlots; ++i) {
        bool expected = false;
        if (g_claimed[i].compare_exchange_strong(expected, true)) {
            std::memcpy(g_paths[i], path_.c_str(), path_.size() + 1);
            g_used[i].store(true);
            slot_ = i;
            break;
        }
    }
}

ScopedTempFile::~ScopedTempFile() {
    if (!path_.empty()) std::remove(path_.c_str());
    free_slot();
}

void ScopedTempFile::free_slot() {
    if (slot_ < 0) return;
    g_used[slot_].store(false);
    g_claimed[slot_].store(false);
    slot_ = -1;
}

void ScopedTempFile::release() {
    path_.clear();
    free_slot();
}
