#pragma once
// VTK reports problems by printing to its output window (stderr) instead of throwing. While a
// VtkMessageCapture lives, every VTK error and warning is collected here instead, so that the
// reader and writer can turn them into one ptet::Error naming the file and nothing is printed.
#include <string>

class vtkObject;

namespace ptet::vtu {

class VtkMessageCapture {
public:
    VtkMessageCapture();
    ~VtkMessageCapture();
    VtkMessageCapture(const VtkMessageCapture&) = delete;
    VtkMessageCapture& operator=(const VtkMessageCapture&) = delete;

    // Also catch the ErrorEvent / WarningEvent of `object` (sent instead of printing when observed).
    void observe(vtkObject* object);

    bool has_errors() const;
    // The first error, without VTK's "ERROR: In FILE, line N" and "vtkClass (0x...):" prefixes.
    std::string first_error() const;
};

}  // namespace ptet::vtu
