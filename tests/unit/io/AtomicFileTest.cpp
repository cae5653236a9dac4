#include "abrade/io/AtomicFile.hpp"
#include "support/InputErrorMessage.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/FdOutputBuffer.hpp"

#include "IoTestSupport.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <ostream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace abrade {
namespace atomic_file_test {

namespace fs = std::filesystem;

using test::inputErrorMessage;

TEST(AtomicFileWriter, CommitReplacesTheFileAndLeavesNoTemporary) {
    const fs::path directory = test::freshTestDirectory("AtomicCommit");
    const fs::path path = directory / "state.txt";
    test::writeTextFile(path, "old content\n");
    {
        AtomicFileWriter writer(path);
        writer.stream() << "new " << 42 << '\n';
        EXPECT_TRUE(fs::exists(writer.temporaryPath()));
        EXPECT_EQ(writer.temporaryPath().parent_path(), directory);
        EXPECT_EQ(writer.temporaryPath().filename().string(),
                  "state.txt.tmp." + std::to_string(::getpid()));
        // Until commit the old file is untouched.
        EXPECT_EQ(test::readFileBytes(path), "old content\n");
        writer.commit();
        EXPECT_THROW(writer.commit(), std::logic_error);
    }
    EXPECT_EQ(test::readFileBytes(path), "new 42\n");
    EXPECT_EQ(test::directoryEntries(directory), std::vector<std::string>{"state.txt"});
}

TEST(AtomicFileWriter, AbandonKeepsTheOldFileAndRemovesTheTemporary) {
    const fs::path directory = test::freshTestDirectory("AtomicAbandon");
    const fs::path kept = directory / "kept.txt";
    test::writeTextFile(kept, "old content\n");
    {
        AtomicFileWriter writer(kept);
        writer.stream() << "half-written";
    }
    {
        AtomicFileWriter writer(directory / "never.txt");
        writer.stream() << "never committed";
    }
    EXPECT_EQ(test::readFileBytes(kept), "old content\n");
    EXPECT_EQ(test::directoryEntries(directory), std::vector<std::string>{"kept.txt"});
}

TEST(AtomicFileWriter, WritesLargeBinaryContentExactly) {
    const fs::path directory = test::freshTestDirectory("AtomicLarge");
    // Larger than the 64 KiB buffer, with NUL bytes: both the buffered and the direct write
    // paths are taken.
    std::string content;
    for (int i = 0; i < 300000; ++i)
        content.push_back(static_cast<char>(i * 7 % 256));
    writeFileAtomically(directory / "big.bin", content);
    EXPECT_EQ(test::readFileBytes(directory / "big.bin"), content);

    AtomicFileWriter writer(directory / "mixed.bin");
    std::string expected;
    for (int i = 0; i < 5000; ++i) {
        writer.stream() << i << ' ';
        writer.stream().write(content.data(), i % 97);
        expected += std::to_string(i) + ' ' + content.substr(0, i % 97);
    }
    writer.commit();
    EXPECT_EQ(test::readFileBytes(directory / "mixed.bin"), expected);
}

TEST(AtomicFileWriter, MissingDirectoryGivesInputErrorNamingThePath) {
    const fs::path path = test::freshTestDirectory("AtomicMissing") / "no" / "such" / "out.vtu";
    const std::string message = inputErrorMessage([&] { AtomicFileWriter writer(path); });
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
    EXPECT_NE(inputErrorMessage([&] { writeFileAtomically(path, "x"); }).find(path.string()),
              std::string::npos);
}

TEST(AtomicFileWriter, ParentThatIsAFileGivesInputError) {
    const fs::path directory = test::freshTestDirectory("AtomicNotDir");
    test::writeTextFile(directory / "plain", "");
    const fs::path path = directory / "plain" / "out.txt";
    const std::string message = inputErrorMessage([&] { writeFileAtomically(path, "x"); });
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("Not a directory"), std::string::npos) << message;
}

TEST(AtomicFileWriter, UnwritableDirectoryGivesInputErrorNamingThePath) {
    const fs::path directory = test::freshTestDirectory("AtomicReadOnly") / "locked";
    fs::create_directory(directory);
    ::chmod(directory.c_str(), 0555);
    // root ignores the mode bits; /sys refuses new files even to root.
    const bool modeIgnored = ::access(directory.c_str(), W_OK) == 0;
    const fs::path path = modeIgnored ? fs::path("/sys/abrade_io_test.vtu") : directory / "a.vtu";
    const std::string message = inputErrorMessage([&] { writeFileAtomically(path, "x"); });
    ::chmod(directory.c_str(), 0755);
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("Permission denied"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(path));
}

// /dev/full fails every write with ENOSPC: the disk-full path, as the writer meets it.
TEST(AtomicFileWriter, FullDiskGivesInputErrorWithTheOsText) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
    FdOutputBuffer direct("/dev/full");
    direct.write("some bytes");
    const std::string message = inputErrorMessage([&] { direct.flushToOs(); });
    EXPECT_NE(message.find("/dev/full"), std::string::npos) << message;
    EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;

    // Through a stream set up as AtomicFileWriter sets its own: the insertion that fills the
    // buffer throws, and so does flush().
    FdOutputBuffer buffer("/dev/full");
    std::ostream stream(&buffer);
    stream.exceptions(std::ios::badbit);
    const std::string big(FdOutputBuffer::kCapacity + 1, 'x');
    EXPECT_NE(inputErrorMessage([&] { stream << big; }).find("No space left"), std::string::npos);
    FdOutputBuffer flushed("/dev/full");
    std::ostream flushedStream(&flushed);
    flushedStream.exceptions(std::ios::badbit);
    flushedStream << "short";
    EXPECT_NE(inputErrorMessage([&] { flushedStream.flush(); }).find("No space left"),
              std::string::npos);
}

} // namespace atomic_file_test
} // namespace abrade
