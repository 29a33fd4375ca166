#include "sim/truck/ode_handles.h"

#include <mutex>

namespace adt::sim::ode {

void EnsureInitialised() {
  static std::once_flag once;
  // dInitODE2 must precede everything else or ODE aborts (FACTS.md). It is never undone: ODE's
  // global state must outlive every World, including static ones.
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

World::World() {
  EnsureInitialised();
  id_ = dWorldCreate();
}
World::~World() { dWorldDestroy(id_); }  // destroys its bodies and non-grouped joints

JointGroup::JointGroup() {
  EnsureInitialised();
  id_ = dJointGroupCreate(0);
}
JointGroup::~JointGroup() { dJointGroupDestroy(id_); }

}  // namespace adt::sim::ode
