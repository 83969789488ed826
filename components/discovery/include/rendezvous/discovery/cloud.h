// Discovery works on the objects library's point clouds and PCD files.
#pragma once

#include "rendezvous/objects/cloud.h"

namespace rendezvous::discovery {

using objects::Cloud;
using objects::MakeCloud;
using objects::ReadPcd;
using objects::WriteLabelledPcd;
using objects::WritePcd;

}  // namespace rendezvous::discovery
