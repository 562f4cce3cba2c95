// The plain-text matrix files of the dataset format (pose files, cam_K.txt, symmetries.txt):
// whitespace-separated decimal numbers, any line layout, '#' starts a comment to the end of the
// line. Shared by the readers and writers of those files.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"

namespace ncslam::io {

// Largest |R^T R - I| entry (and last-row deviation) accepted for a rigid transform read from
// text; files written with 6 decimals are well inside it.
inline constexpr double kRigidTolerance = 1e-4;

// The whole file as a string. Throws std::runtime_error naming the file when it is missing, is
// a directory, or cannot be read.
std::string ReadTextFile(const std::filesystem::path& path);

// Writes `text` to the file, whole or not at all (io/atomic_file.h: a temporary renamed over
// it). Throws std::runtime_error naming the file when it cannot be written.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

// The non-empty lines of a text in the dataset's number-file style: '#' starts a comment to the
// end of the line, tokens are whitespace-separated; lines with no token are skipped.
struct TokenLine {
  int line_number = 0;  // counting from 1
  std::vector<std::string> tokens;
};
std::vector<TokenLine> TokenLines(const std::string& text);

// All numbers of a matrix text file, in reading order. Throws std::runtime_error naming the file
// when it is missing, holds a token that is not a number, or holds NaN or inf.
std::vector<double> ReadNumbers(const std::filesystem::path& path);

// Converts 16 row-major numbers to a rigid transform. Throws std::runtime_error with `what`
// (e.g. the file name) when the matrix is not rigid within kRigidTolerance: last row not
// [0 0 0 1], rotation block not orthonormal, or a reflection.
SE3 RigidTransformFromRowMajor(const double* values, const std::string& what);

// A number printed with the fewest digits that read back to exactly the same double (-0 is
// printed as 0).
std::string FormatExact(double value);

// The 4x4 matrix of T as four lines of four numbers (exact round trip).
std::string FormatTransform(const SE3& T);

}  // namespace ncslam::io
