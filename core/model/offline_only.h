// Included first by every offline header (core/train, networks.h, torch_util.h,
// torch_generator.h): they belong to the LibTorch tools, and a runtime target (core/model's
// runtime, core/pipeline, core/judge, the editor, the `styleerd` binary) that includes one
// fails to build here instead of linking LibTorch by accident (docs/ARCHITECTURE.md).
// Targets that link styleerd_model_torch get STYLEERD_OFFLINE_TOOLS from it.
#pragma once

#ifndef STYLEERD_OFFLINE_TOOLS
#error "offline header (LibTorch tooling) included by a runtime target; see docs/ARCHITECTURE.md"
#endif
