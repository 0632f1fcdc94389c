#pragma once
// Writes a file atomically: the content goes to a temporary file in the same directory, which
// is flushed to disk and renamed over the target. On any failure the temporary is removed and
// the target is left as it was.
#include <functional>
#include <string>

namespace vkskel {

// Calls write(temp_path) to produce the content, then fsyncs and renames it to path.
// Throws vkskel::Error (one line) when the directory is unwritable or the rename fails;
// rethrows whatever write throws. Either way no partial file is left behind.
void write_file_atomically(const std::string& path,
                           const std::function<void(const std::string& temp_path)>& write);

// Convenience: writes the bytes of text to path atomically.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace vkskel
