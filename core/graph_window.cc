#include "ncslam/core/graph_window.h"

namespace ncslam {

GraphWindow GraphWindow::Everything() {
  GraphWindow window;
  window.everything_ = true;
  return window;
}

}  // namespace ncslam
