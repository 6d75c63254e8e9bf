// The OpenGL 3.3 core functions Blendmetric's renderer and the Dear ImGui OpenGL3 backend
// call, loaded as function pointers from whichever context backend is current (OSMesa or
// GLFW). Loading through the backend, not by linking libGL, is what lets one binary draw
// both offscreen with OSMesa and in a window: the two libraries export the same symbols.
#pragma once

#include <GL/glcorearb.h>

#include "blendmetric/render/gl_loader.h"

#define BLENDMETRIC_GL_FUNCTIONS(X)                                            \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                                   \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                                     \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                                         \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                               \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)                             \
  X(PFNGLBINDSAMPLERPROC, glBindSampler)                                       \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                                       \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                               \
  X(PFNGLBLENDEQUATIONPROC, glBlendEquation)                                   \
  X(PFNGLBLENDEQUATIONSEPARATEPROC, glBlendEquationSeparate)                   \
  X(PFNGLBLENDFUNCPROC, glBlendFunc)                                           \
  X(PFNGLBLENDFUNCSEPARATEPROC, glBlendFuncSeparate)                           \
  X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer)                               \
  X(PFNGLBUFFERDATAPROC, glBufferData)                                         \
  X(PFNGLBUFFERSUBDATAPROC, glBufferSubData)                                   \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)                 \
  X(PFNGLCLEARPROC, glClear)                                                   \
  X(PFNGLCLEARCOLORPROC, glClearColor)                                         \
  X(PFNGLCLIPCONTROLPROC, glClipControl)                                       \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                                   \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                                   \
  X(PFNGLCREATESHADERPROC, glCreateShader)                                     \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                                   \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)                         \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                                   \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)                       \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                                     \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                                 \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)                         \
  X(PFNGLDEPTHFUNCPROC, glDepthFunc)                                           \
  X(PFNGLDEPTHMASKPROC, glDepthMask)                                           \
  X(PFNGLDETACHSHADERPROC, glDetachShader)                                     \
  X(PFNGLDISABLEPROC, glDisable)                                               \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                                         \
  X(PFNGLDRAWELEMENTSPROC, glDrawElements)                                     \
  X(PFNGLDRAWELEMENTSBASEVERTEXPROC, glDrawElementsBaseVertex)                 \
  X(PFNGLENABLEPROC, glEnable)                                                 \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)               \
  X(PFNGLDISABLEVERTEXATTRIBARRAYPROC, glDisableVertexAttribArray)             \
  X(PFNGLVERTEXATTRIB3FPROC, glVertexAttrib3f)                                 \
  X(PFNGLFINISHPROC, glFinish)                                                 \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)               \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)                     \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                                         \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                               \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                             \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                                       \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                               \
  X(PFNGLGETATTRIBLOCATIONPROC, glGetAttribLocation)                           \
  X(PFNGLGETERRORPROC, glGetError)                                             \
  X(PFNGLGETINTEGERVPROC, glGetIntegerv)                                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                           \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                     \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                             \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                                       \
  X(PFNGLGETSTRINGPROC, glGetString)                                           \
  X(PFNGLGETSTRINGIPROC, glGetStringi)                                         \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                         \
  X(PFNGLISENABLEDPROC, glIsEnabled)                                           \
  X(PFNGLISPROGRAMPROC, glIsProgram)                                           \
  X(PFNGLLINEWIDTHPROC, glLineWidth)                                           \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                                       \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                                       \
  X(PFNGLPOLYGONMODEPROC, glPolygonMode)                                       \
  X(PFNGLPOLYGONOFFSETPROC, glPolygonOffset)                                   \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                                         \
  X(PFNGLREADPIXELSPROC, glReadPixels)                                         \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, glRenderbufferStorageMultisample) \
  X(PFNGLSCISSORPROC, glScissor)                                               \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                                     \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                                         \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                                   \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                                           \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                                           \
  X(PFNGLUNIFORM2FPROC, glUniform2f)                                           \
  X(PFNGLUNIFORM3FPROC, glUniform3f)                                           \
  X(PFNGLUNIFORM4FPROC, glUniform4f)                                           \
  X(PFNGLUNIFORMMATRIX3FVPROC, glUniformMatrix3fv)                             \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                             \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                                         \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)                       \
  X(PFNGLVIEWPORTPROC, glViewport)

// Each function is a pointer named blendmetric_<name>; the macros let code (ours and the
// ImGui backend's) call the usual GL names.
#define BLENDMETRIC_GL_DECLARE(type, name) extern type blendmetric_##name;
extern "C" {
BLENDMETRIC_GL_FUNCTIONS(BLENDMETRIC_GL_DECLARE)
}
#undef BLENDMETRIC_GL_DECLARE

#define glActiveTexture blendmetric_glActiveTexture
#define glAttachShader blendmetric_glAttachShader
#define glBindBuffer blendmetric_glBindBuffer
#define glBindFramebuffer blendmetric_glBindFramebuffer
#define glBindRenderbuffer blendmetric_glBindRenderbuffer
#define glBindSampler blendmetric_glBindSampler
#define glBindTexture blendmetric_glBindTexture
#define glBindVertexArray blendmetric_glBindVertexArray
#define glBlendEquation blendmetric_glBlendEquation
#define glBlendEquationSeparate blendmetric_glBlendEquationSeparate
#define glBlendFunc blendmetric_glBlendFunc
#define glBlendFuncSeparate blendmetric_glBlendFuncSeparate
#define glBlitFramebuffer blendmetric_glBlitFramebuffer
#define glBufferData blendmetric_glBufferData
#define glBufferSubData blendmetric_glBufferSubData
#define glCheckFramebufferStatus blendmetric_glCheckFramebufferStatus
#define glClear blendmetric_glClear
#define glClearColor blendmetric_glClearColor
#define glClipControl blendmetric_glClipControl
#define glCompileShader blendmetric_glCompileShader
#define glCreateProgram blendmetric_glCreateProgram
#define glCreateShader blendmetric_glCreateShader
#define glDeleteBuffers blendmetric_glDeleteBuffers
#define glDeleteFramebuffers blendmetric_glDeleteFramebuffers
#define glDeleteProgram blendmetric_glDeleteProgram
#define glDeleteRenderbuffers blendmetric_glDeleteRenderbuffers
#define glDeleteShader blendmetric_glDeleteShader
#define glDeleteTextures blendmetric_glDeleteTextures
#define glDeleteVertexArrays blendmetric_glDeleteVertexArrays
#define glDepthFunc blendmetric_glDepthFunc
#define glDepthMask blendmetric_glDepthMask
#define glDetachShader blendmetric_glDetachShader
#define glDisable blendmetric_glDisable
#define glDrawArrays blendmetric_glDrawArrays
#define glDrawElements blendmetric_glDrawElements
#define glDrawElementsBaseVertex blendmetric_glDrawElementsBaseVertex
#define glEnable blendmetric_glEnable
#define glEnableVertexAttribArray blendmetric_glEnableVertexAttribArray
#define glDisableVertexAttribArray blendmetric_glDisableVertexAttribArray
#define glVertexAttrib3f blendmetric_glVertexAttrib3f
#define glFinish blendmetric_glFinish
#define glFramebufferRenderbuffer blendmetric_glFramebufferRenderbuffer
#define glFramebufferTexture2D blendmetric_glFramebufferTexture2D
#define glGenBuffers blendmetric_glGenBuffers
#define glGenFramebuffers blendmetric_glGenFramebuffers
#define glGenRenderbuffers blendmetric_glGenRenderbuffers
#define glGenTextures blendmetric_glGenTextures
#define glGenVertexArrays blendmetric_glGenVertexArrays
#define glGetAttribLocation blendmetric_glGetAttribLocation
#define glGetError blendmetric_glGetError
#define glGetIntegerv blendmetric_glGetIntegerv
#define glGetProgramInfoLog blendmetric_glGetProgramInfoLog
#define glGetProgramiv blendmetric_glGetProgramiv
#define glGetShaderInfoLog blendmetric_glGetShaderInfoLog
#define glGetShaderiv blendmetric_glGetShaderiv
#define glGetString blendmetric_glGetString
#define glGetStringi blendmetric_glGetStringi
#define glGetUniformLocation blendmetric_glGetUniformLocation
#define glIsEnabled blendmetric_glIsEnabled
#define glIsProgram blendmetric_glIsProgram
#define glLineWidth blendmetric_glLineWidth
#define glLinkProgram blendmetric_glLinkProgram
#define glPixelStorei blendmetric_glPixelStorei
#define glPolygonMode blendmetric_glPolygonMode
#define glPolygonOffset blendmetric_glPolygonOffset
#define glReadBuffer blendmetric_glReadBuffer
#define glReadPixels blendmetric_glReadPixels
#define glRenderbufferStorageMultisample blendmetric_glRenderbufferStorageMultisample
#define glScissor blendmetric_glScissor
#define glShaderSource blendmetric_glShaderSource
#define glTexImage2D blendmetric_glTexImage2D
#define glTexParameteri blendmetric_glTexParameteri
#define glUniform1f blendmetric_glUniform1f
#define glUniform1i blendmetric_glUniform1i
#define glUniform2f blendmetric_glUniform2f
#define glUniform3f blendmetric_glUniform3f
#define glUniform4f blendmetric_glUniform4f
#define glUniformMatrix3fv blendmetric_glUniformMatrix3fv
#define glUniformMatrix4fv blendmetric_glUniformMatrix4fv
#define glUseProgram blendmetric_glUseProgram
#define glVertexAttribPointer blendmetric_glVertexAttribPointer
#define glViewport blendmetric_glViewport
