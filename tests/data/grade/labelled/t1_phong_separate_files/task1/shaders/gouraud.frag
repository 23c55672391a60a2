varying vec3 point_color;
void main()
{
    gl_FragColor = vec4( point_color, 1.0 );
}
