#pragma once
// A student's controllers in a process of their own (docs/teaching.md, "Students' code is
// untrusted"): the checker's item runs the plant and measures it in its own process, and the
// kit's controllers run in a sandboxed child (lab4/Sandbox.h) that it talks to over two pipes,
// once per servo tick. The student's code never shares an address space with the plant, the
// recording or the item's result: what it can do is return torques.
//
// The child is `osclab check lab4 --serve --controllers KIT` (a Python kit's hands off to
// Python by itself); the parent registers its controllers in a session as declarations whose
// controllers forward each call (start, torques, desired) and read the reply. The child's
// input carries what the kit reads (Kit.h, osclab.lab4): t, q, q̇, the parameters, the tip's
// position and rotation, the twist, J, J̇q̇, M, b, G, Λ, μ, p, J̄ and the singularity flags.

#include <memory>
#include <string>
#include <vector>

#include "control/UserController.h"
#include "lab4/Sandbox.h"

namespace osclab::lab4 {

/// The parent's side: the child serving the kit, started at construction. Every call throws
/// std::runtime_error with one line when the child's code raised, or when the child ended
/// ("crashed: signal 11 ...", "ran out of its CPU time").
class KitServer {
  public:
    /// `program`: this program (CheckOptions::program); `dir`: the child's folder (writable,
    /// its log there); `readable`: what it may read besides the system's folders.
    KitServer(const std::vector<std::string>& program, const std::string& kit,
              const std::string& dir, const std::vector<std::string>& readable,
              const SandboxLimits& limits);
    ~KitServer();
    KitServer(const KitServer&) = delete;
    KitServer& operator=(const KitServer&) = delete;

    /// The kit's controllers as declarations for Session::addController(d, true): each start
    /// starts the student's controller in the child.
    std::vector<ControllerDeclaration> declarations();

    struct Impl;

  private:
    std::shared_ptr<Impl> m_;
};

/// The child's side: loads the kit and answers on file descriptors 3 (in) and 4 (out) until the
/// parent closes them. Returns the exit code.
int serveKit(const std::string& kit);

}  // namespace osclab::lab4
