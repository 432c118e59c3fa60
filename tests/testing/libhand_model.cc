#include "testing/libhand_model.h"

#include <memory>

#include "testing/test_data.h"

namespace handpose::testing {

const HandModel* LibHandRightModel() {
  static const std::unique_ptr<HandModel> model = []() -> std::unique_ptr<HandModel> {
    const auto path = SharedDataFile(kLibHandRightModel);
    if (!path) return nullptr;
    return std::make_unique<HandModel>(LoadHandModel(*path));
  }();
  return model.get();
}

const HandModel& DefaultHandModel() {
  static const HandModel model = LoadHandModel(DefaultHandModelPath());
  return model;
}

}  // namespace handpose::testing
