#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

#include "io_test_util.hpp"
#include "test_support.hpp"

namespace {

TEST(ImageFile, MissingEmptyAndUnknownFiles) {
  test::TempDir dir;
  const std::string missing = dir.file("missing.exr");
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(missing); }),
            missing + ": cannot open the file: No such file or directory");
  test::write_text(dir.file("empty.exr"), "");
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(dir.file("empty.exr")); }),
            dir.file("empty.exr") + ": the file is empty");
  test::write_text(dir.file("text.exr"), "hello world");
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(dir.file("text.exr")); }),
            dir.file("text.exr") +
                ": unrecognised image format (expected OpenEXR, Radiance .hdr, PFM, TIFF or PNG)");
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(dir.path()); }).rfind(dir.path() + ": ", 0),
            0u);
}

TEST(ImageFile, FormatFromExtension) {
  EXPECT_EQ(tonemap::format_from_extension("a/b.EXR"), tonemap::FileFormat::OpenExr);
  EXPECT_EQ(tonemap::format_from_extension("x.png"), tonemap::FileFormat::Png);
  EXPECT_EQ(test::io_error_of([] { tonemap::format_from_extension("x.jpg"); }),
            "x.jpg: unknown output format '.jpg' (use .exr, .hdr, .pfm or .png)");
  EXPECT_EQ(test::io_error_of([] { tonemap::format_from_extension("dir.d/file"); }),
            "dir.d/file: unknown output format '.' (use .exr, .hdr, .pfm or .png)");
}

TEST(AtomicWrite, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  test::TempDir dir;
  const std::string out = dir.file("out.exr");
  test::write_text(out, "precious");
  tonemap::Image bad(0, 0, 3);  // invalid size: refused before anything is written
  EXPECT_NE(test::io_error_of([&] { tonemap::write_exr(out, bad); }), "(no error)");
  EXPECT_EQ(test::read_text(out), "precious");
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1u);
}

TEST(AtomicWrite, ReplacesTheOldFileWholeAndCannotWriteIntoAMissingFolder) {
  test::TempDir dir;
  const std::string out = dir.file("out.pfm");
  test::write_text(out, "old");
  tonemap::write_pfm(out, tonemap::Image(2, 2, 3, 1.0f));
  EXPECT_EQ(tonemap::read_image(out).data, std::vector<float>(12, 1.0f));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(static_cast<mode_t>(std::filesystem::status(out).permissions()),
            0666 & ~mask);  // not mkstemp's 0600
  const std::string nowhere = dir.file("no/such/dir/x.png");
  EXPECT_EQ(test::io_error_of([&] { tonemap::write_png(nowhere, tonemap::Image8(1, 1, 3)); }),
            nowhere + ": cannot create the output file: No such file or directory");
}

}  // namespace
