#include "converters/vtu/vtk_messages.h"

#include <vtkCallbackCommand.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkCommand.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <vector>

namespace ptet::vtu {

namespace {

std::vector<std::string> g_errors;

void record_error(const char* text) { g_errors.emplace_back(text ? text : "unknown VTK error"); }

// An output window that keeps errors and drops everything else.
class CollectingOutputWindow : public vtkOutputWindow {
public:
    static CollectingOutputWindow* New();
    vtkTypeMacro(CollectingOutputWindow, vtkOutputWindow);
    void DisplayText(const char*) override {}
    void DisplayErrorText(const char* text) override { record_error(text); }
    void DisplayWarningText(const char*) override {}
    void DisplayGenericWarningText(const char*) override {}
    void DisplayDebugText(const char*) override {}
};
vtkStandardNewMacro(CollectingOutputWindow);

void on_vtk_event(vtkObject*, unsigned long event, void*, void* call_data) {
    if (event == vtkCommand::ErrorEvent) record_error(static_cast<const char*>(call_data));
}

vtkOutputWindow* g_previous = nullptr;
vtkLogger::Verbosity g_previous_verbosity = vtkLogger::VERBOSITY_INFO;

std::string trimmed(std::string text) {
    // "ERROR: In /path/vtkXMLReader.cxx, line 123\nvtkXMLUnstructuredGridReader (0x5555): message"
    const auto newline = text.find('\n');
    if (text.rfind("ERROR:", 0) == 0 && newline != std::string::npos) text = text.substr(newline + 1);
    const auto paren = text.find("): ");
    if (text.rfind("vtk", 0) == 0 && paren != std::string::npos && paren < 80) text = text.substr(paren + 3);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (auto& c : text)
        if (c == '\n') c = ' ';
    return text;
}

}  // namespace

VtkMessageCapture::VtkMessageCapture() {
    g_errors.clear();
    g_previous = vtkOutputWindow::GetInstance();
    if (g_previous) g_previous->Register(nullptr);
    vtkOutputWindow::SetInstance(vtkSmartPointer<CollectingOutputWindow>::New());
    // Unobserved VTK errors are also sent to VTK's logger, which prints to stderr on its own.
    g_previous_verbosity = vtkLogger::GetCurrentVerbosityCutoff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

VtkMessageCapture::~VtkMessageCapture() {
    vtkOutputWindow::SetInstance(g_previous);
    if (g_previous) g_previous->UnRegister(nullptr);
    g_previous = nullptr;
    vtkLogger::SetStderrVerbosity(g_previous_verbosity);
}

void VtkMessageCapture::observe(vtkObject* object) {
    vtkNew<vtkCallbackCommand> callback;
    callback->SetCallback(on_vtk_event);
    object->AddObserver(vtkCommand::ErrorEvent, callback);
    object->AddObserver(vtkCommand::WarningEvent, callback);
}

bool VtkMessageCapture::has_errors() const { return !g_errors.empty(); }

std::string VtkMessageCapture::first_error() const { return g_errors.empty() ? "" : trimmed(g_errors.front()); }

}  // namespace ptet::vtu
