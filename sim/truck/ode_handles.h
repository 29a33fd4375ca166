// RAII owners for the ODE C API, all in one place (private to sim/truck: this header includes
// <ode/ode.h>, so no public header may include it). OdeLibrary initialises ODE once per process
// and makes the calling thread's ODE data available; World and JointGroup own their handles.
#pragma once

#include <ode/ode.h>

namespace adt::sim::ode {

// Call before any other ODE function on a thread; cheap after the first call.
void EnsureInitialised();

class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  dWorldID get() const { return id_; }

 private:
  dWorldID id_ = nullptr;
};

class JointGroup {
 public:
  JointGroup();
  ~JointGroup();
  JointGroup(const JointGroup&) = delete;
  JointGroup& operator=(const JointGroup&) = delete;
  dJointGroupID get() const { return id_; }
  void Empty() { dJointGroupEmpty(id_); }

 private:
  dJointGroupID id_ = nullptr;
};

}  // namespace adt::sim::ode
