// Golden-image check (tests/golden/goldens.cmake registers one CTest test per golden).
//
//   golden_check --golden G.png --actual A.png --diff D.png --fail F --failpercent P
//                --hardfail H -- PROGRAM ARGS...
// runs PROGRAM ARGS... --out A.png, then compares A with G the way OpenImageIO's idiff does
// (../shared/reference/accuracy.md section 8): a pixel fails when a channel differs by more
// than F; the check fails when more than P percent of pixels fail or any channel differs by
// more than H.  It prints max / RMS / PSNR and, on failure, writes a diff scaled to its maximum.
// With VR_UPDATE_GOLDENS=1 it copies the actual image over the golden instead (look at it!).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace {

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

int usage() {
    std::fprintf(stderr, "usage: golden_check --golden G --actual A --diff D --fail F "
                         "--failpercent P --hardfail H -- PROGRAM ARGS...\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string golden, actual, diff;
    double fail = 0.004, failpercent = 0.02, hardfail = 0.012;
    int i = 1;
    for (; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--") { ++i; break; }
        if (i + 1 >= argc) return usage();
        const std::string value = argv[++i];
        if (arg == "--golden") golden = value;
        else if (arg == "--actual") actual = value;
        else if (arg == "--diff") diff = value;
        else if (arg == "--fail") fail = std::stod(value);
        else if (arg == "--failpercent") failpercent = std::stod(value);
        else if (arg == "--hardfail") hardfail = std::stod(value);
        else return usage();
    }
    if (golden.empty() || actual.empty() || diff.empty() || i >= argc) return usage();

    // 1. Render the actual image.
    std::filesystem::create_directories(std::filesystem::path(actual).parent_path());
    std::filesystem::remove(actual);
    std::string command;
    for (int k = i; k < argc; ++k) command += shell_quote(argv[k]) + " ";
    command += "--out " + shell_quote(actual);
    std::printf("run: %s\n", command.c_str());
    std::fflush(stdout);
    const int status = std::system(command.c_str());
    if (status != 0) {
        std::fprintf(stderr, "FAIL: the program exited with status %d\n", status);
        return 1;
    }

    // 2. Update mode: the actual image becomes the golden.
    if (const char* update = std::getenv("VR_UPDATE_GOLDENS"); update && std::string(update) == "1") {
        std::filesystem::copy_file(actual, golden, std::filesystem::copy_options::overwrite_existing);
        std::printf("UPDATED %s from %s: open it and check it before committing\n", golden.c_str(), actual.c_str());
        return 0;
    }
    if (!std::filesystem::exists(golden)) {
        std::fprintf(stderr, "FAIL: no golden %s (make it with scripts/update_goldens.sh, then look at it)\n",
                     golden.c_str());
        return 1;
    }

    // 3. Compare as idiff does.
    OIIO::ImageBuf expected_image(golden), actual_image(actual);
    if (!expected_image.read() || !actual_image.read()) {
        std::fprintf(stderr, "FAIL: cannot read %s or %s\n", golden.c_str(), actual.c_str());
        return 1;
    }
    const OIIO::ImageSpec& es = expected_image.spec();
    const OIIO::ImageSpec& as = actual_image.spec();
    if (es.width != as.width || es.height != as.height || es.nchannels != as.nchannels) {
        std::fprintf(stderr, "FAIL: size %dx%dx%d differs from the golden's %dx%dx%d\n", as.width,
                     as.height, as.nchannels, es.width, es.height, es.nchannels);
        return 1;
    }
    const auto result = OIIO::ImageBufAlgo::compare(actual_image, expected_image, float(fail), float(fail));
    const double pixels = double(es.width) * es.height;
    const double fail_pct = 100.0 * double(result.nfail) / pixels;
    std::printf("golden %s: max %.6f (%.2f/255) at (%d,%d), RMS %.6f, PSNR %.2f dB, "
                "%llu pixels over %.4f (%.4f%%, allowed %.4f%%), hardfail %.4f\n",
                golden.c_str(), result.maxerror, result.maxerror * 255.0, result.maxx, result.maxy,
                result.rms_error, result.PSNR, (unsigned long long)result.nfail, fail, fail_pct,
                failpercent, hardfail);
    const bool ok = fail_pct <= failpercent && result.maxerror <= hardfail;
    if (!ok) {
        OIIO::ImageBuf difference = OIIO::ImageBufAlgo::absdiff(actual_image, expected_image);
        const float scale = result.maxerror > 0 ? float(1.0 / result.maxerror) : 1.0f;
        difference = OIIO::ImageBufAlgo::mul(difference, scale);
        difference.write(diff);
        std::fprintf(stderr, "FAIL: see the actual image %s and the diff %s (scaled x%.1f)\n",
                     actual.c_str(), diff.c_str(), scale);
        return 1;
    }
    std::printf("PASS\n");
    return 0;
}
