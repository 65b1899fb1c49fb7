#include "dump_vtk.h"

#include "format.h"
#include "line_reader.h"
#include "parse_number.h"

#include <vtkDataArray.h>
#include <vtkGenericDataObjectReader.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkSmartPointer.h>
#include <vtkVariant.h>
#include <vtkXMLGenericDataObjectReader.h>

#include <cmath>
#include <fstream>

namespace sinter {

namespace {

std::string extension(const std::string &path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  return dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : path.substr(dot);
}

} // namespace

std::string vtk_message_text(std::string text) {
  // The first line says where in VTK ("ERROR: In FILE, line N", "Generic Warning: In ...").
  if (const auto line_end = text.find('\n');
      line_end != std::string::npos && text.substr(0, line_end).find(", line ") != std::string::npos)
    text = text.substr(line_end + 1);
  if (const auto prefix = text.find("): "); prefix != std::string::npos && text.rfind("vtk", 0) == 0)
    text = text.substr(prefix + 3);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
    text.pop_back();
  return text;
}

namespace {

// VTK's output window while a frame is read: keeps the first error (or else warning) of the readers
// and the objects inside them, instead of printing it; read_vtk_frame turns it into an InputError.
class KeepingOutputWindow : public vtkOutputWindow {
public:
  static KeepingOutputWindow *New();
  void DisplayErrorText(const char *text) override { keep(error, text); }
  void DisplayWarningText(const char *text) override { keep(warning, text); }
  void DisplayGenericWarningText(const char *text) override { keep(warning, text); }
  void DisplayText(const char *) override {}
  void DisplayDebugText(const char *) override {}
  // The message of the first error, else of the first warning, without VTK's "ERROR: In FILE, line N"
  // and "vtkClass (0x...): " prefixes; empty when there was none.
  std::string message() const { return vtk_message_text(!error.empty() ? error : warning); }

private:
  static void keep(std::string &first, const char *text) {
    if (first.empty() && text != nullptr)
      first = text;
  }
  std::string error, warning;
};
vtkStandardNewMacro(KeepingOutputWindow);

// The readers' messages go to a KeepingOutputWindow during the life of this object.
class KeptMessages {
public:
  KeptMessages()
      : previous_(vtkOutputWindow::GetInstance()), verbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
    vtkObject::GlobalWarningDisplayOn();
    vtkOutputWindow::SetInstance(window_);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF); // VTK's log would print them too
  }
  ~KeptMessages() {
    vtkOutputWindow::SetInstance(previous_);
    vtkLogger::SetStderrVerbosity(verbosity_);
  }
  KeptMessages(const KeptMessages &) = delete;
  KeptMessages &operator=(const KeptMessages &) = delete;
  std::string message() const { return window_->message(); }

private:
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkLogger::Verbosity verbosity_;
  vtkNew<KeepingOutputWindow> window_;
};

// A value for the error messages: the shortest text that reads back to it, or nan, inf, -inf.
std::string value_text(double v) {
  if (std::isnan(v))
    return "nan";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  return format_number(v);
}

std::int64_t step_from_name(const std::string &path) {
  const auto slash = path.find_last_of('/');
  const std::string name = path.substr(slash == std::string::npos ? 0 : slash + 1);
  const auto last = name.find_last_of("0123456789");
  if (last == std::string::npos)
    throw InputError(path + ": no step number in the file name (LIGGGHTS writes it for '*')");
  auto first = last;
  while (first > 0 && std::isdigit(static_cast<unsigned char>(name[first - 1])))
    --first;
  std::int64_t step = 0;
  if (!parse_integer(std::string_view(name).substr(first, last + 1 - first), step))
    throw InputError(path + ": step number in the file name is out of range");
  return step;
}

vtkDataArray *scalar_array(vtkPointSet *data, const char *name, const std::string &path) {
  vtkDataArray *array = data->GetPointData()->GetArray(name);
  if (array == nullptr)
    return nullptr;
  if (array->GetNumberOfComponents() != 1 || array->GetNumberOfTuples() != data->GetNumberOfPoints())
    throw InputError(path + ": point array '" + name + "' must have one value per point");
  return array;
}

} // namespace

bool is_vtk_file(const std::string &path) {
  const std::string e = extension(path);
  // .vtr, .vts and .vti are read too, to be refused as data sets without particles (LIGGGHTS writes
  // its box as a .vtr or .vtk rectilinear grid).
  return e == ".vtk" || e == ".vtp" || e == ".vtu" || e == ".vtr" || e == ".vts" || e == ".vti";
}

void read_vtk_frame(const std::string &path, Frame &frame) {
  std::ifstream file(path);
  if (!file)
    throw InputError(path + ": cannot open");
  if (file.peek() == std::ifstream::traits_type::eof())
    throw InputError(path + ": empty file, not a VTK frame");
  const KeptMessages messages; // errors come back as InputError, not on VTK's output window
  vtkSmartPointer<vtkDataObject> output;
  if (extension(path) == ".vtk") {
    vtkNew<vtkGenericDataObjectReader> reader;
    reader->SetFileName(path.c_str());
    // Every SCALARS, VECTORS and FIELD section, not only the first of each kind (the default).
    reader->ReadAllScalarsOn();
    reader->ReadAllVectorsOn();
    reader->ReadAllFieldsOn();
    reader->Update();
    output = reader->GetOutput();
  } else {
    vtkNew<vtkXMLGenericDataObjectReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    output = reader->GetOutput();
  }
  if (const std::string message = messages.message(); !message.empty())
    throw InputError(path + ": " + printable(message, 300));
  vtkPointSet *data = vtkPointSet::SafeDownCast(output);
  if (data == nullptr)
    throw InputError(path + ": not a VTK point data set (" +
                     (output ? std::string(output->GetClassName()) : std::string("unreadable")) +
                     "); LIGGGHTS bounding-box files are not frames");
  vtkDataArray *ids = scalar_array(data, "id", path);
  vtkDataArray *radius = scalar_array(data, "radius", path);
  vtkDataArray *diameter = radius ? nullptr : scalar_array(data, "diameter", path);
  vtkDataArray *type = scalar_array(data, "type", path);
  if (ids == nullptr)
    throw InputError(path + ": no point array 'id'");
  if (radius == nullptr && diameter == nullptr)
    throw InputError(path + ": no point array 'radius' or 'diameter'");

  const auto n = static_cast<std::size_t>(data->GetNumberOfPoints());
  frame.source = path;
  frame.first_line = 0;
  frame.step_line = 0;
  frame.step = step_from_name(path);
  frame.box.reset();
  frame.unwrapped = true;
  frame.resize(n);
  frame.type.resize(type ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<vtkIdType>(i);
    double r[3];
    data->GetPoint(k, r);
    frame.x[i] = r[0];
    frame.y[i] = r[1];
    frame.z[i] = r[2];
    // Ids of an integer array are read as integers: through a double, those above 2^53 would round to
    // their neighbours' (and the Int64 ids sinter-post writes would not read back).
    const vtkVariant id_value = ids->GetVariantValue(k);
    const bool integer_id = id_value.IsNumeric() && !id_value.IsFloat() && !id_value.IsDouble() &&
                            !id_value.IsUnsignedLongLong() && !id_value.IsUnsignedLong();
    const double id = integer_id ? 0 : ids->GetTuple1(k);
    const double t = type ? type->GetTuple1(k) : 0;
    const double size = (radius ? radius : diameter)->GetTuple1(k); // as read
    frame.radius[i] = radius ? size : 0.5 * size;
    const auto integral = [](double v, double limit) { return std::abs(v) < limit && v == std::floor(v); };
    const auto bad = [&](const std::string &what) {
      throw InputError(path + ": point " + std::to_string(i) + ": " + what);
    };
    if (!position_in_range(r[0], r[1], r[2]))
      bad("position (" + value_text(r[0]) + ", " + value_text(r[1]) + ", " + value_text(r[2]) +
          ") is out of range (accepted: each coordinate " + kLengthRange + ")");
    if (!integer_id && !integral(id, 9e18))
      bad("id " + value_text(id) + " is not an integer of magnitude below 9e18");
    if (!integral(t, 2e9))
      bad("type " + value_text(t) + " is not an integer of magnitude below 2e9");
    if (!size_in_range(size))
      bad(std::string(radius ? "radius " : "diameter ") + value_text(size) +
          " is out of range (accepted: " + kSizeRange + ")");
    frame.id[i] =
        integer_id ? static_cast<std::int64_t>(id_value.ToTypeInt64()) : static_cast<std::int64_t>(id);
    if (type)
      frame.type[i] = static_cast<int>(t);
  }
}

} // namespace sinter
