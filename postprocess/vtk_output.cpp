#include "vtk_output.h"

#include "dump_vtk.h"
#include "format.h"
#include "frame.h"

#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>

namespace sinter {

namespace {

template <class VtkArray, class T>
void add_array(vtkPolyData *data, const char *name, const std::vector<T> &values, int components = 1) {
  vtkNew<VtkArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  data->GetPointData()->AddArray(array);
}

// The error messages of the objects it observes, joined by "; ".
class KeptErrors : public vtkCommand {
public:
  static KeptErrors *New() { return new KeptErrors; }
  void Execute(vtkObject *, unsigned long, void *data) override {
    if (data != nullptr)
      text += (text.empty() ? "" : "; ") + vtk_message_text(static_cast<const char *>(data));
  }
  std::string text;
};

} // namespace

bool vtk_output_name(const std::string &name) {
  static const std::regex kNames(R"(sinter\.pvd|sinter_-?[0-9]+\.vtp)");
  return std::regex_match(name, kNames);
}

VtkSeriesWriter::VtkSeriesWriter(std::string directory) : directory_(std::move(directory)) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error)
    throw InputError(directory_ + ": cannot create directory: " + error.message());
  // The collection of an earlier run, which finish() rewrites: a run that stops early leaves none rather
  // than one that mixes that run's frames with this one's files of the same names.
  const std::string collection = directory_ + "/sinter.pvd";
  std::filesystem::remove(collection, error);
  if (error)
    throw InputError(collection + ": cannot remove the collection of an earlier run: " + error.message());
}

VtkSeriesWriter::~VtkSeriesWriter() {
  if (writing_.valid())
    writing_.wait(); // its error, if any, is lost with the one that ends the run
}

void VtkSeriesWriter::wait() {
  if (writing_.valid())
    writing_.get();
}

void VtkSeriesWriter::write(std::int64_t step, double time, const ParticleFields &f) {
  wait();
  const auto n = static_cast<vtkIdType>(f.id.size());
  vtkSmartPointer<vtkPolyData> data = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(n);
  double *xyz = coordinates->GetPointer(0);
  for (vtkIdType k = 0; k < n; ++k) {
    xyz[3 * k] = f.x[k];
    xyz[3 * k + 1] = f.y[k];
    xyz[3 * k + 2] = f.z[k];
  }
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  // One vertex cell per point (point k is cell k): offsets 0 .. n, connectivity 0 .. n - 1.
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(n + 1);
  std::iota(offsets->GetPointer(0), offsets->GetPointer(0) + n + 1, vtkIdType{0});
  connectivity->SetNumberOfTuples(n);
  std::iota(connectivity->GetPointer(0), connectivity->GetPointer(0) + n, vtkIdType{0});
  vtkNew<vtkCellArray> vertices;
  vertices->SetData(offsets, connectivity);
  data->SetPoints(points);
  data->SetVerts(vertices);
  add_array<vtkTypeInt64Array>(data, "id", f.id);
  if (!f.type.empty())
    add_array<vtkIntArray>(data, "type", f.type);
  add_array<vtkDoubleArray>(data, "radius", f.radius);
  add_array<vtkIntArray>(data, "coordination", f.coordination);
  add_array<vtkDoubleArray>(data, "displacement", f.displacement, 3);
  add_array<vtkDoubleArray>(data, "theta_deg", f.theta_deg);
  add_array<vtkDoubleArray>(data, "distance_change", f.distance_change);
  data->GetPointData()->SetActiveScalars("coordination");

  const std::string name = "sinter_" + std::to_string(step) + ".vtp";
  written_.emplace_back(time, name);
  // The thread holds the only reference to the data, which this one no longer touches.
  writing_ = std::async(std::launch::async, [data = std::move(data), path = directory_ + "/" + name] {
    vtkNew<vtkXMLPolyDataWriter> writer;
    // Its errors (and its executive's) come to this thread, not to VTK's output window (shared by all
    // threads). Write() returns 1 when it could not open the file: the errors tell.
    vtkNew<KeptErrors> errors, pipeline_errors; // the pipeline's repeat the writer's at length
    writer->AddObserver(vtkCommand::ErrorEvent, errors);
    writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipeline_errors);
    writer->SetFileName(path.c_str());
    writer->SetInputData(data);
    writer->SetDataModeToAppended();
    writer->SetCompressorTypeToLZ4();
    writer->EncodeAppendedDataOff(); // raw bytes, not base64: a third smaller, and much faster to write
    const bool written = writer->Write() == 1;
    if (written && errors->text.empty() && pipeline_errors->text.empty())
      return;
    // A failure while writing (a full disk) reports no error of the writer's own, only its code.
    const unsigned long code = writer->GetErrorCode();
    const std::string why = !errors->text.empty() ? errors->text
                            : code != vtkErrorCode::NoError
                                ? std::string(vtkErrorCode::GetStringFromErrorCode(code))
                                : pipeline_errors->text.substr(0, pipeline_errors->text.find('\n'));
    throw InputError(path + ": cannot write" + (why.empty() ? "" : ": " + why));
  });
}

std::vector<std::string> VtkSeriesWriter::finish() {
  wait();
  const std::string path = directory_ + "/sinter.pvd";
  std::ofstream out(path);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto &[time, name] : written_) {
    out << "    <DataSet timestep=\"" << format_number(time) << "\" part=\"0\" file=\"" << name << "\"/>\n";
  }
  out << "  </Collection>\n</VTKFile>\n";
  if (!out.flush())
    throw InputError(path + ": cannot write");
  std::vector<std::string> names;
  for (const auto &[time, name] : written_)
    names.push_back(name);
  std::sort(names.begin(), names.end());
  std::vector<std::string> others;
  std::error_code error;
  for (const auto &entry : std::filesystem::directory_iterator(directory_, error)) {
    const std::string name = entry.path().filename().string();
    if (name != "sinter.pvd" && vtk_output_name(name) &&
        !std::binary_search(names.begin(), names.end(), name))
      others.push_back(name);
  }
  std::sort(others.begin(), others.end());
  return others;
}

} // namespace sinter
