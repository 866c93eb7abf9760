// Ctrl-C during a render must not leave a partial image: temporary files registered here are
// removed by the SIGINT/SIGTERM handler before the program exits with status 130.
#pragma once

#include <string>

// Installs the handler (idempotent; the image writer calls it).
void install_interrupt_handler();

// Registers `path` for removal on interrupt or when the guard dies still holding it.
class ScopedTempFile {
public:
    explicit ScopedTempFile(std::string path);
    ~ScopedTempFile();
    void release();   // the file was renamed into place: nothing to remove
    ScopedTempFile(const ScopedTempFile&) = delete;
    ScopedTempFile& operator=(const ScopedTempFile&) = delete;

private:
    void free_slot();
    std::string path_;
    int slot_ = -1;
};
