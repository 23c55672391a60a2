// The glint debugger in VS Code: runs `glint dap` for each debug session of
// type "glint", and the command "glint: debug pixel…".
const vscode = require('vscode');
const fs = require('fs');
const path = require('path');

function glintPath() {
  return vscode.workspace.getConfiguration('glint').get('path') || 'glint';
}

// Asks for "x, y" in image coordinates; undefined when cancelled.
async function askPixel() {
  const answer = await vscode.window.showInputBox({
    prompt: 'Pixel to debug: x, y in image coordinates (origin at the top left, as in the PNG)',
    placeHolder: '250, 250',
    validateInput: (text) => (/^\s*\d+\s*,\s*\d+\s*$/.test(text) ? undefined : 'two whole numbers: x, y'),
  });
  if (answer === undefined) return undefined;
  return answer.split(',').map((part) => Number(part.trim()));
}

// The launch's program for the file being edited: a page or scene as it is,
// a .frag with the .vert of the same name beside it (or one asked for).
async function programFor(file) {
  if (!file.endsWith('.frag')) return { program: file };
  const sibling = file.replace(/\.frag$/, '.vert');
  if (fs.existsSync(sibling)) return { program: file, vertex: sibling };
  const picked = await vscode.window.showOpenDialog({
    title: 'The vertex shader to draw this fragment shader with',
    filters: { 'Vertex shader': ['vert'] },
    defaultUri: vscode.Uri.file(path.dirname(file)),
  });
  return picked && picked.length ? { program: file, vertex: picked[0].fsPath } : undefined;
}

async function debugPixel() {
  const editor = vscode.window.activeTextEditor;
  if (!editor) {
    vscode.window.showErrorMessage('glint: open the page, scene or .frag to debug first.');
    return;
  }
  const pixel = await askPixel();
  if (!pixel) return;
  const program = await programFor(editor.document.fileName);
  if (!program) return;
  const folder = vscode.workspace.getWorkspaceFolder(editor.document.uri);
  await vscode.debug.startDebugging(folder, {
    type: 'glint',
    request: 'launch',
    name: `glint: pixel ${pixel[0]}, ${pixel[1]}`,
    ...program,
    pixel,
    stopOnEntry: true,
  });
}

function activate(context) {
  context.subscriptions.push(
    vscode.debug.registerDebugAdapterDescriptorFactory('glint', {
      createDebugAdapterDescriptor() {
        return new vscode.DebugAdapterExecutable(glintPath(), ['dap']);
      },
    }),
    vscode.commands.registerCommand('glint.debugPixel', debugPixel),
  );
}

function deactivate() {}

module.exports = { activate, deactivate };
