#pragma once

#include <softgrain/base/parameter_file.h>
#include <softgrain/io/contact_problem_recorder.h>

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>

namespace softgrain
{
  /// A runnable scene described by a prm file. Constructing a scene parses and checks
  /// all its input (throwing InputError); run() is the first thing that touches the
  /// output directory.
  class Scene
  {
  public:
    virtual ~Scene() = default;
    virtual void
    run() = 0;
    /// Goes on with an earlier run of this scene from its checkpoint (softgrain
    /// --resume DIR, the scene built from DIR/parameters.prm). The scenes that write
    /// none say so (InputError).
    virtual void
    resume();
    /// Before run() or resume(): write the contact problems that @p settings choose
    /// (softgrain --write-contact-problems). The scenes without contact solves, or with
    /// fewer levels than settings.from_level, say so (InputError).
    virtual void
    record_contact_problems(const ContactProblemRecorder::Settings &settings);
  };

  namespace scenes
  {
    /// Declares every parameter of every scene (for --print-parameters and parsing).
    void
    declare_parameters(dealii::ParameterHandler &prm);

    /// Builds the scene named by the top-level "Scene" entry: only what it needs.
    std::unique_ptr<Scene>
    create(dealii::ParameterHandler &prm);

    /// Declares every parameter and reads @p filename (with its includes); throws
    /// InputError on any problem with the file. Returns the files as read.
    ParameterFile
    read_parameter_file(dealii::ParameterHandler &prm, const std::string &filename);

    /// read_parameter_file, then create; a scene's InputError that names a parameter
    /// gets the file and line that set it.
    std::unique_ptr<Scene>
    create_from_file(dealii::ParameterHandler &prm, const std::string &filename);
  } // namespace scenes
} // namespace softgrain
