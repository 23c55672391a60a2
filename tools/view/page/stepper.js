// Stepping through one invocation's trace (schema glint-trace/2) in the
// browser, with no request per step. The stops are glint debug's: before the
// first statement, then the start of each visit of a line (another line,
// file or inlined call than the step before; a loop's increment and its next
// test are one visit), then the end. step, next and finish and their
// reverses move as glint debug's commands of those names do, so the server's
// debugger, asked for stop K, stands where the page stands.

function sameFrame(a, b) {
  return a.function === b.function && a.line === b.line && a.column === b.column;
}

function sameCall(a, b) {
  return a.length === b.length && a.every((frame, i) => sameFrame(frame, b[i]));
}

// Whether call stack `stack` is inside the call `call` (has it as a prefix).
function inside(stack, call) {
  return stack.length >= call.length && call.every((frame, i) => sameFrame(frame, stack[i]));
}

export class Stepper {
  constructor(trace) {
    this.steps = trace && Array.isArray(trace.steps) ? trace.steps : [];
    this.stops = [];
    for (let position = 0; position <= this.steps.length; ++position) {
      if (this.lineStart(position)) this.stops.push(position);
    }
    this.index = 0;
  }

  lineStart(position) {
    if (position === 0 || position >= this.steps.length) return true;
    const step = this.steps[position], before = this.steps[position - 1];
    return step.line !== before.line || step.file !== before.file || !sameCall(step.call_stack, before.call_stack);
  }

  get position() { return this.stops[this.index]; }
  get finished() { return this.position >= this.steps.length; }
  get lastIndex() { return this.stops.length - 1; }
  // The statement about to run, or null at the end.
  get current() { return this.finished ? null : this.steps[this.position]; }

  callAt(position) { return position < this.steps.length ? this.steps[position].call_stack : []; }
  depthAt(position) { return this.callAt(position).length; }

  // Whether a breakpoint (a Set of "file:line") stops at stop `index`.
  breaksAt(index, breakpoints) {
    const position = this.stops[index];
    if (position >= this.steps.length) return false;
    const step = this.steps[position];
    return breakpoints.has(`${step.file}:${step.line}`);
  }

  goTo(index) {
    this.index = Math.max(0, Math.min(this.lastIndex, index));
    return '';
  }

  step() {
    if (this.finished) return "The shader has finished; reverse commands go back.";
    return this.goTo(this.index + 1);
  }

  next(breakpoints) {
    if (this.finished) return "The shader has finished; reverse commands go back.";
    const depth = this.depthAt(this.position);
    for (let index = this.index + 1; index <= this.lastIndex; ++index) {
      const position = this.stops[index];
      if (position >= this.steps.length || this.depthAt(position) <= depth || this.breaksAt(index, breakpoints)) {
        return this.goTo(index);
      }
    }
    return this.goTo(this.lastIndex);
  }

  finish(breakpoints) {
    const call = this.callAt(this.position);
    if (call.length === 0) return '"finish" is not meaningful in the outermost frame (main).';
    for (let index = this.index + 1; index <= this.lastIndex; ++index) {
      const position = this.stops[index];
      if (position >= this.steps.length || !inside(this.callAt(position), call) || this.breaksAt(index, breakpoints)) {
        return this.goTo(index);
      }
    }
    return this.goTo(this.lastIndex);
  }

  continueForward(breakpoints) {
    if (this.finished) return "The shader has finished; reverse commands go back.";
    for (let index = this.index + 1; index <= this.lastIndex; ++index) {
      if (this.breaksAt(index, breakpoints)) return this.goTo(index);
    }
    return this.goTo(this.lastIndex);
  }

  reverseStep() {
    if (this.index === 0) return 'No more reverse-execution history.';
    return this.goTo(this.index - 1);
  }

  reverseNext() {
    if (this.index === 0) return 'No more reverse-execution history.';
    const depth = this.depthAt(this.position);
    for (let index = this.index - 1; index > 0; --index) {
      if (this.depthAt(this.stops[index]) <= depth) return this.goTo(index);
    }
    return this.goTo(0);
  }

  reverseFinish() {
    const call = this.callAt(this.position);
    if (call.length === 0) return '"finish" is not meaningful in the outermost frame (main).';
    // Back to the statement that made the call, then to the start of its line.
    let position = this.position - 1;
    while (position > 0 && inside(this.callAt(position), call)) --position;
    let index = this.index;
    while (index > 0 && this.stops[index] > position) --index;
    return this.goTo(index);
  }

  reverseContinue(breakpoints) {
    for (let index = this.index - 1; index > 0; --index) {
      if (this.breaksAt(index, breakpoints)) return this.goTo(index);
    }
    this.goTo(0);
    return this.breaksAt(0, breakpoints) ? '' : 'No more reverse-execution history.';
  }

  // Each variable's latest value before the current stop: name -> {value, line, index}.
  variables() {
    const latest = new Map();
    for (let position = 0; position < this.position; ++position) {
      const step = this.steps[position];
      for (const written of step.values) latest.set(written.name, { value: written.value, line: step.line, index: position });
    }
    return latest;
  }

  // What each line wrote the last time it ran before the current stop, as an
  // IDE shows values inline: "file:line" -> [{name, value}].
  inlineValues() {
    const byLine = new Map();
    for (let position = 0; position < this.position; ++position) {
      const step = this.steps[position];
      const key = `${step.file}:${step.line}`;
      // A new visit of the line replaces what an earlier one wrote (a loop's last iteration shows).
      if (this.lineStart(position) || !byLine.has(key)) byLine.set(key, []);
      const shown = byLine.get(key);
      for (const written of step.values) {
        const same = shown.findIndex((entry) => entry.name === written.name);
        if (same >= 0) shown.splice(same, 1);
        shown.push({ name: written.name, value: written.value });
      }
    }
    return byLine;
  }
}
