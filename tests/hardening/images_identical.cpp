// images_identical A B: exit 0 when the two images have the same size and bit-identical float
// pixels (read by common/image.h read_image), 1 when they differ (the first differing pixel is
// printed), 2 when one cannot be read.  Used by determinism.sh.
#include <cstdio>
#include <cstring>
#include <exception>

#include "image.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: images_identical A B\n");
        return 2;
    }
    Image a, b;
    try {
        a = read_image(argv[1]);
        b = read_image(argv[2]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "images_identical: %s\n", e.what());
        return 2;
    }
    if (a.width != b.width || a.height != b.height) {
        std::printf("%s is %d x %d, %s is %d x %d\n", argv[1], a.width, a.height, argv[2], b.width, b.height);
        return 1;
    }
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            if (std::memcmp(&a.at(x, y), &b.at(x, y), sizeof(glm::vec4)) != 0) {
                const glm::vec4 p = a.at(x, y), q = b.at(x, y);
                std::printf("pixel (%d, %d) differs: (%.9g %.9g %.9g %.9g) vs (%.9g %.9g %.9g %.9g)\n", x, y,
                            p.r, p.g, p.b, p.a, q.r, q.g, q.b, q.a);
                return 1;
            }
    return 0;
}
