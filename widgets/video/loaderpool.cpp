// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/loaderpool.h"

#include <QThreadPool>

namespace hp::ui {

QThreadPool* loaderPool()
{
    static QThreadPool pool;
    return &pool;
}

} // namespace hp::ui
